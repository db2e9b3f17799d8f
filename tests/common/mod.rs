//! Image comparison with a tolerance for the stored snapshots.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// Where stored snapshots live.
pub fn snapshot_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/snapshots")
        .join(format!("{name}.png"))
}

/// Compares `image` with the stored `name.png`: a pixel differs when a channel differs by
/// more than 24/255; at most 0.5 % of the pixels may differ. With `UPDATE_SNAPSHOTS` set,
/// or when no stored image exists yet and `UPDATE_SNAPSHOTS` is set, the image is stored.
pub fn compare(name: &str, image: &image::RgbaImage) {
    let path = snapshot_path(name);
    let update = std::env::var("UPDATE_SNAPSHOTS").is_ok_and(|v| !v.is_empty() && v != "0");
    if update {
        image.save(&path).expect("store snapshot");
        return;
    }
    let stored = image::open(&path)
        .unwrap_or_else(|e| {
            panic!(
                "{}: {e} (record it with UPDATE_SNAPSHOTS=1)",
                path.display()
            )
        })
        .to_rgba8();
    assert_eq!(
        stored.dimensions(),
        image.dimensions(),
        "{name}: size changed"
    );
    let differing = stored
        .pixels()
        .zip(image.pixels())
        .filter(|(a, b)| a.0.iter().zip(b.0).any(|(x, y)| x.abs_diff(y) > 24))
        .count();
    let allowed = (image.width() * image.height()) as usize / 200;
    if differing > allowed {
        let new = path.with_extension("new.png");
        image.save(&new).expect("write new snapshot");
        panic!(
            "{name}: {differing} pixels differ (allowed {allowed}); see {}",
            new.display()
        );
    }
}
