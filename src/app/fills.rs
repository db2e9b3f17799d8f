//! The window's shapes drawn without egui's shader where they need no texture, since
//! that shader costs about 73 CPU-ns a pixel on lavapipe (see [`crate::render::fill`]):
//! an egui plugin rewrites each frame's shapes before they are tessellated.
//! - Each large plain rectangle (the panels' backgrounds, the plots' frames, the
//!   translucent legends) becomes a plain fill of its inside by [`FillPipeline`] (whole
//!   pixels, clear of its rounded corners, stroke and anti-aliased edge) and the rectangle
//!   itself as egui draws it, clipped to the bands around that inside (none along a crisp
//!   edge), so the pixels are the ones egui drew and egui covers only the bands.
//! - Then each run of consecutive untextured shapes under one clip (rectangles, the bands,
//!   lines, the plots' curves and grids) is tessellated here by egui and drawn by
//!   [`FlatPipeline`], whose fragments are egui's vertex colours without its texture
//!   sampling: the same pixels. Text and images stay egui's.

use crate::render::fill::FillPipeline;
use crate::render::flat::{FlatMesh, FlatPipeline};
use eframe::egui::emath::GuiRounding;
use eframe::egui::{self, Color32, Rect, Shape, epaint};
use eframe::egui_wgpu;
use eframe::epaint::ClippedShape;

/// The smallest inside, in physical pixels, worth a fill of its own (a button stays
/// egui's: a paint callback breaks egui's batch of meshes).
const MIN_FILL_PIXELS: f32 = 4096.0;

/// A plain fill of the paint callback's viewport, opaque or translucent.
struct FillCallback {
    fill: Color32,
}

impl egui_wgpu::CallbackTrait for FillCallback {
    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut eframe::wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(p) = resources.get::<FillPipeline>() {
            // The premultiplied colour; for an sRGB target decoded as egui's shader decodes
            // it, channel by channel, alpha kept.
            let gamma = self.fill.to_normalized_gamma_f32();
            let rgba = if p.is_srgb() {
                let [r, g, b, _] = self
                    .fill
                    .to_array()
                    .map(egui::ecolor::linear_f32_from_gamma_u8);
                [r, g, b, gamma[3]]
            } else {
                gamma
            };
            p.paint(pass, rgba);
        }
    }
}

/// The egui plugin that splits the large plain rectangles of each frame's output.
struct OpaqueFills;

impl egui::Plugin for OpaqueFills {
    fn debug_name(&self) -> &'static str {
        "tiedarch plain fills"
    }

    fn output_hook(&mut self, ctx: &egui::Context, output: &mut egui::FullOutput) {
        let ppp = output.pixels_per_point;
        let shapes = split_fills(std::mem::take(&mut output.shapes), ppp);
        output.shapes = flat_runs(ctx, shapes, ppp);
    }
}

/// A run of egui's untextured shapes, tessellated by egui, drawn by [`FlatPipeline`].
struct FlatCallback {
    /// egui's vertices as bytes ([`crate::render::flat::VERTEX_BYTES`] each).
    vertices: Vec<u8>,
    indices: Vec<u32>,
    /// Uploaded in `prepare`, drawn in `paint`.
    uploaded: std::sync::Mutex<Option<FlatMesh>>,
}

impl egui_wgpu::CallbackTrait for FlatCallback {
    fn prepare(
        &self,
        device: &eframe::wgpu::Device,
        queue: &eframe::wgpu::Queue,
        screen: &egui_wgpu::ScreenDescriptor,
        _encoder: &mut eframe::wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<eframe::wgpu::CommandBuffer> {
        if let Some(p) = resources.get::<FlatPipeline>() {
            let points = screen
                .size_in_pixels
                .map(|v| v as f32 / screen.pixels_per_point);
            let mesh = p.upload(device, queue, points, &self.vertices, &self.indices);
            *self.uploaded.lock().unwrap_or_else(|e| e.into_inner()) = Some(mesh);
        }
        Vec::new()
    }

    fn paint(
        &self,
        info: egui::PaintCallbackInfo,
        pass: &mut eframe::wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let uploaded = self.uploaded.lock().unwrap_or_else(|e| e.into_inner());
        if let (Some(p), Some(mesh)) = (resources.get::<FlatPipeline>(), uploaded.as_ref()) {
            p.paint(pass, mesh, info.screen_size_px);
        }
    }
}

/// Whether egui tessellates `shape` without a texture (its vertices at the font atlas's
/// white texel): a rectangle without a brush, a line segment, a path. (Text and images
/// are textured; a circle may be drawn from the atlas's prepared discs.)
fn untextured(shape: &Shape) -> bool {
    match shape {
        Shape::Rect(r) => r.brush.is_none(),
        Shape::LineSegment { .. } | Shape::Path(_) => true,
        _ => false,
    }
}

/// egui's tessellation of `shapes` as one list of triangles (vertices as bytes, indices
/// into them), in their order; None where a triangle reads the texture after all.
fn flat_triangles(
    ctx: &egui::Context,
    shapes: Vec<ClippedShape>,
    ppp: f32,
) -> Option<(Vec<u8>, Vec<u32>)> {
    let (mut vertices, mut indices) = (Vec::new(), Vec::new());
    for p in ctx.tessellate(shapes, ppp) {
        let epaint::Primitive::Mesh(m) = p.primitive else {
            return None;
        };
        let white = m.texture_id == egui::TextureId::default()
            && m.vertices.iter().all(|v| v.uv == epaint::WHITE_UV);
        if !white {
            return None;
        }
        let base = (vertices.len() / crate::render::flat::VERTEX_BYTES as usize) as u32;
        vertices.extend_from_slice(bytemuck::cast_slice(&m.vertices));
        indices.extend(m.indices.iter().map(|i| base + i));
    }
    Some((vertices, indices))
}

/// The shapes in the same order, each run of consecutive untextured shapes under one clip
/// tessellated here, as egui would, and drawn by one [`FlatCallback`] over the screen.
/// A run whose triangles turn out to read the texture after all stays egui's.
pub fn flat_runs(ctx: &egui::Context, shapes: Vec<ClippedShape>, ppp: f32) -> Vec<ClippedShape> {
    let screen = ctx.content_rect();
    let mut out = Vec::with_capacity(shapes.len());
    let mut run: Vec<ClippedShape> = Vec::new();
    let flush = |run: &mut Vec<ClippedShape>, out: &mut Vec<ClippedShape>| {
        let Some(clip) = run.first().map(|s| s.clip_rect) else {
            return;
        };
        let shapes = std::mem::take(run);
        match flat_triangles(ctx, shapes.clone(), ppp) {
            None => out.extend(shapes),
            Some((vertices, indices)) if !indices.is_empty() => {
                let callback = FlatCallback {
                    vertices,
                    indices,
                    uploaded: std::sync::Mutex::new(None),
                };
                let shape = egui_wgpu::Callback::new_paint_callback(screen, callback);
                out.push(ClippedShape::new(clip, shape));
            }
            Some(_) => {}
        }
    };
    for s in shapes {
        let joins = untextured(&s.shape)
            && s.transform_after_tessellation == egui::emath::TSTransform::IDENTITY;
        if !joins || run.first().is_some_and(|r| r.clip_rect != s.clip_rect) {
            flush(&mut run, &mut out);
        }
        if joins {
            run.push(s);
        } else {
            out.push(s);
        }
    }
    flush(&mut run, &mut out);
    out
}

/// Registers the fill and flat pipelines and the plugin; false without wgpu (egui then
/// draws every shape itself).
pub fn install(cc: &eframe::CreationContext<'_>) -> bool {
    let Some(rs) = cc.wgpu_render_state.as_ref() else {
        return false;
    };
    let mut renderer = rs.renderer.write();
    let resources = &mut renderer.callback_resources;
    resources.insert(FillPipeline::new(&rs.device, rs.target_format));
    resources.insert(FlatPipeline::new(&rs.device, rs.target_format));
    drop(renderer);
    cc.egui_ctx.add_plugin(OpaqueFills);
    true
}

/// The shapes in the same order, each large plain rectangle split (nested lists
/// flattened, as the tessellator would walk them).
pub fn split_fills(shapes: Vec<ClippedShape>, pixels_per_point: f32) -> Vec<ClippedShape> {
    let mut out = Vec::with_capacity(shapes.len());
    for s in shapes {
        if s.transform_after_tessellation == egui::emath::TSTransform::IDENTITY {
            push(&mut out, s.clip_rect, s.shape, pixels_per_point);
        } else {
            out.push(s);
        }
    }
    out
}

fn push(out: &mut Vec<ClippedShape>, clip: Rect, shape: Shape, ppp: f32) {
    match shape {
        Shape::Vec(shapes) => {
            for s in shapes {
                push(out, clip, s, ppp);
            }
        }
        Shape::Rect(r) => match inside(&r, clip, ppp) {
            Some(Inside { rect: inner, crisp }) => {
                let fill =
                    egui_wgpu::Callback::new_paint_callback(inner, FillCallback { fill: r.fill });
                out.push(ClippedShape::new(inner, fill));
                let (l, t, rr, b) = (inner.left(), inner.top(), inner.right(), inner.bottom());
                let (x0, y0, x1, y1) = (clip.left(), clip.top(), clip.right(), clip.bottom());
                // Top, bottom, left, right; none beyond a crisp edge (nothing of r there).
                let bands = [
                    Rect::from_min_max(egui::pos2(x0, y0), egui::pos2(x1, t)),
                    Rect::from_min_max(egui::pos2(x0, b), egui::pos2(x1, y1)),
                    Rect::from_min_max(egui::pos2(x0, t), egui::pos2(l, b)),
                    Rect::from_min_max(egui::pos2(rr, t), egui::pos2(x1, b)),
                ];
                for (band, crisp) in bands.into_iter().zip(crisp) {
                    if band.is_positive() && !crisp {
                        out.push(ClippedShape::new(band, r.clone()));
                    }
                }
            }
            None => out.push(ClippedShape::new(clip, r)),
        },
        s => out.push(ClippedShape::new(clip, s)),
    }
}

/// The part of a rectangle that egui paints in its plain fill colour, in whole physical
/// pixels.
struct Inside {
    rect: Rect,
    /// Its top, bottom, left and right edges where they are the rectangle's own crisp
    /// edges ([`crisp_pixels`]): egui paints nothing of it beyond them.
    crisp: [bool; 4],
}

/// The part of `r` inside `clip` that egui paints in its plain fill colour; None for a
/// transparent, blurred, textured or turned rectangle, or one whose inside is under
/// [`MIN_FILL_PIXELS`].
fn inside(r: &epaint::RectShape, clip: Rect, ppp: f32) -> Option<Inside> {
    let plain = r.blur_width == 0.0 && r.brush.is_none() && r.angle == 0.0;
    if !plain || r.fill == Color32::TRANSPARENT {
        return None;
    }
    let crisp = crisp_pixels(r, ppp);
    let inner = match crisp {
        Some(pixels) => pixels.intersect(clip),
        None => {
            let stroke = match r.stroke_kind {
                epaint::StrokeKind::Inside => r.stroke.width,
                epaint::StrokeKind::Middle => 0.5 * r.stroke.width,
                epaint::StrokeKind::Outside => 0.0,
            };
            // Corners, stroke, and a pixel and a half for egui's rounding of the edge to
            // pixels (half a pixel) and its anti-aliased edge (half a pixel inwards).
            let c = r.corner_radius;
            let margin = f32::from(c.nw.max(c.ne).max(c.sw).max(c.se)) + stroke + 1.5 / ppp;
            r.rect.shrink(margin).intersect(clip)
        }
    };
    let px = Rect::from_min_max(
        (inner.min.to_vec2() * ppp).ceil().to_pos2(),
        (inner.max.to_vec2() * ppp).floor().to_pos2(),
    );
    if !px.is_positive() || px.area() < MIN_FILL_PIXELS {
        return None;
    }
    let rect = px / ppp;
    let edges = |r: Rect| [r.top(), r.bottom(), r.left(), r.right()];
    let crisp = match crisp {
        Some(pixels) => {
            let own = edges(pixels);
            let mut at = [false; 4];
            for ((at, a), b) in at.iter_mut().zip(edges(rect)).zip(own) {
                *at = (a - b).abs() * ppp < 1e-3;
            }
            at
        }
        None => [false; 4],
    };
    Some(Inside { rect, crisp })
}

/// Where egui fills `r` exactly, without anti-aliasing, its rectangle in whole pixels:
/// no stroke, square corners, and the tessellator's rounding of a rectangle to pixels
/// (its default, for the inside and outside stroke kinds), so that its feathered edge,
/// half a pixel either side of a pixel boundary, covers the pixels inside in full and
/// those outside not at all; and wider and taller than two pixels (egui draws a thinner
/// one as a line).
fn crisp_pixels(r: &epaint::RectShape, ppp: f32) -> Option<Rect> {
    let rounded = r.round_to_pixels != Some(false)
        && matches!(
            r.stroke_kind,
            epaint::StrokeKind::Inside | epaint::StrokeKind::Outside
        );
    let square = r.corner_radius == egui::CornerRadius::ZERO;
    let pixels = r.rect.round_to_pixels(ppp);
    (rounded && square && r.stroke.is_empty() && pixels.size().min_elem() * ppp > 2.0)
        .then_some(pixels)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(r: Rect, radius: u8, fill: Color32) -> Shape {
        Shape::Rect(epaint::RectShape::new(
            r,
            radius,
            fill,
            egui::Stroke::new(1.0, Color32::GRAY),
            epaint::StrokeKind::Inside,
        ))
    }

    #[test]
    fn a_large_plain_rectangle_becomes_a_fill_of_its_inside_and_itself_around_it() {
        // Opaque (a panel) and translucent (a legend) alike.
        for fill in [Color32::from_gray(27), Color32::from_black_alpha(160)] {
            let r = Rect::from_min_max(egui::pos2(10.3, 20.0), egui::pos2(410.0, 220.6));
            let clip = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(300.0, 600.0));
            let out = split_fills(vec![ClippedShape::new(clip, rect(r, 2, fill))], 1.0);
            // The inside reaches the clip's right edge: no band there.
            assert_eq!(out.len(), 4);
            let Shape::Callback(cb) = &out[0].shape else {
                panic!("{:?}", out[0].shape)
            };
            // Whole pixels, clear of the radius, the stroke and the edge; inside the clip.
            assert_eq!(
                cb.rect,
                Rect::from_min_max(egui::pos2(15.0, 25.0), egui::pos2(300.0, 216.0))
            );
            assert_eq!(out[0].clip_rect, cb.rect);
            // The bands tile the clip around the inside, each the rectangle as it was.
            let area: f32 = out.iter().map(|s| s.clip_rect.area()).sum();
            assert!((area - clip.area()).abs() < 1e-3, "{area}");
            for s in &out[1..] {
                assert_eq!(s.shape, rect(r, 2, fill));
                assert!(!s.clip_rect.intersects(cb.rect.shrink(1e-3)));
            }
        }
    }

    #[test]
    fn a_crisp_rectangle_is_filled_whole_without_bands_but_where_its_clip_cuts_it() {
        // No stroke, square corners: egui rounds it to [10, 20] - [410, 221] and paints
        // exactly those pixels.
        let r = Rect::from_min_max(egui::pos2(10.3, 20.0), egui::pos2(410.0, 220.6));
        let crisp = Shape::Rect(epaint::RectShape::filled(r, 0, Color32::from_gray(27)));
        let fill_of = |out: &[ClippedShape]| match &out[0].shape {
            Shape::Callback(cb) => cb.rect,
            other => panic!("{other:?}"),
        };
        // Clipped on a pixel boundary: the fill alone.
        let clip = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(300.0, 600.0));
        let out = split_fills(vec![ClippedShape::new(clip, crisp.clone())], 1.0);
        assert_eq!(out.len(), 1);
        assert_eq!(
            fill_of(&out),
            Rect::from_min_max(egui::pos2(10.0, 20.0), egui::pos2(300.0, 221.0))
        );
        // Clipped inside a pixel: egui keeps the band the clip cuts.
        let clip = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(300.5, 600.0));
        let out = split_fills(vec![ClippedShape::new(clip, crisp.clone())], 1.0);
        assert_eq!(out.len(), 2);
        assert_eq!(fill_of(&out).right(), 300.0);
        assert_eq!(out[1].shape, crisp);
        assert_eq!(
            out[1].clip_rect,
            Rect::from_min_max(egui::pos2(300.0, 20.0), egui::pos2(300.5, 221.0))
        );
    }

    #[test]
    fn runs_of_untextured_shapes_under_one_clip_become_one_flat_callback_each_in_order() {
        let ctx = egui::Context::default();
        ctx.run_ui(egui::RawInput::default(), |_| {})
            .textures_delta
            .clear();
        let clip = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(400.0, 300.0));
        let other = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(200.0, 300.0));
        let line = |y: f32| {
            Shape::line_segment(
                [egui::pos2(10.0, y), egui::pos2(300.0, y)],
                (1.0, Color32::RED),
            )
        };
        let small = rect(
            Rect::from_min_size(egui::pos2(5.0, 5.0), egui::vec2(60.0, 20.0)),
            2,
            Color32::BLUE,
        );
        let text = ctx.fonts_mut(|f| {
            Shape::text(
                f,
                egui::pos2(20.0, 20.0),
                egui::Align2::LEFT_TOP,
                "ϑ = 0.38",
                egui::FontId::default(),
                Color32::WHITE,
            )
        });
        let shapes = vec![
            ClippedShape::new(clip, line(10.0)),
            ClippedShape::new(clip, small.clone()),
            ClippedShape::new(clip, text.clone()),
            ClippedShape::new(clip, line(20.0)),
            ClippedShape::new(other, line(30.0)),
        ];
        let out = flat_runs(&ctx, shapes, 1.0);
        let kinds: Vec<(&str, Rect)> = out
            .iter()
            .map(|s| {
                let kind = match &s.shape {
                    Shape::Callback(_) => "flat",
                    Shape::Text(_) => "text",
                    _ => "egui",
                };
                (kind, s.clip_rect)
            })
            .collect();
        // The line and the rectangle in one run; the text stays egui's and ends it; the
        // last line has a clip of its own.
        assert_eq!(
            kinds,
            [
                ("flat", clip),
                ("text", clip),
                ("flat", clip),
                ("flat", other)
            ]
        );
        // A run's triangles are egui's own, in one list.
        let run = vec![
            ClippedShape::new(clip, line(10.0)),
            ClippedShape::new(clip, small),
        ];
        let (vertices, indices) = flat_triangles(&ctx, run.clone(), 1.0).expect("untextured");
        let tessellated = ctx.tessellate(run, 1.0);
        let epaint::Primitive::Mesh(mesh) = &tessellated[0].primitive else {
            unreachable!()
        };
        assert_eq!(tessellated.len(), 1);
        assert_eq!(vertices, bytemuck::cast_slice::<_, u8>(&mesh.vertices));
        assert_eq!(indices, mesh.indices);
        // Text is textured: no flat triangles for it.
        assert!(flat_triangles(&ctx, vec![ClippedShape::new(clip, text)], 1.0).is_none());
    }

    #[test]
    fn small_blurred_and_nested_shapes_stay_egui_s_in_their_order() {
        let clip = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(800.0, 600.0));
        let small = rect(
            Rect::from_min_size(egui::pos2(5.0, 5.0), egui::vec2(60.0, 20.0)),
            2,
            Color32::RED,
        );
        let blurred = Shape::Rect(
            epaint::RectShape::filled(
                Rect::from_min_size(egui::pos2(5.0, 50.0), egui::vec2(400.0, 300.0)),
                0,
                Color32::from_black_alpha(160),
            )
            .with_blur_width(8.0),
        );
        let line = Shape::line_segment(
            [egui::pos2(0.0, 0.0), egui::pos2(9.0, 9.0)],
            (1.0, Color32::RED),
        );
        let nested = Shape::Vec(vec![
            small.clone(),
            Shape::Vec(vec![blurred.clone(), line.clone()]),
        ]);
        let out = split_fills(vec![ClippedShape::new(clip, nested)], 2.0);
        let shapes: Vec<&Shape> = out.iter().map(|s| &s.shape).collect();
        assert_eq!(shapes, [&small, &blurred, &line]);
        assert!(out.iter().all(|s| s.clip_rect == clip));
    }
}
