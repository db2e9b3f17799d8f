//! Every WGSL shader in `shaders/` parses and validates with naga (the version wgpu uses),
//! so a broken shader fails here and not in a user's window.

use std::path::Path;

#[test]
fn every_shader_validates_with_naga() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).expect("shaders/ is readable") {
        let path = entry.expect("directory entry").path();
        if path.extension().is_none_or(|e| e != "wgsl") {
            continue;
        }
        let source = std::fs::read_to_string(&path).expect("shader is UTF-8");
        let module = naga::front::wgsl::parse_str(&source)
            .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&source)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
        checked += 1;
    }
    assert!(checked >= 2, "no shader found in {}", dir.display());
}

#[test]
fn the_pipeline_embeds_the_shader_files() {
    use tiedarch::render::flat::FLAT_WGSL;
    use tiedarch::render::pipeline::{BLIT_WGSL, MEMBERS_WGSL};
    for (name, embedded) in [
        ("members.wgsl", MEMBERS_WGSL),
        ("blit.wgsl", BLIT_WGSL),
        ("flat.wgsl", FLAT_WGSL),
    ] {
        let on_disk = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("shaders")
                .join(name),
        )
        .expect(name);
        assert_eq!(embedded, on_disk, "{name}");
    }
}
