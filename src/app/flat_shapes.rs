//! The window's and the page's shapes drawn without egui's shader where they need no
//! texture: on lavapipe (llvmpipe) egui-wgpu 0.37's fragment shader costs about 73 CPU-ns
//! a pixel whatever it draws ([`crate::render::flat`]). An egui plugin rewrites each
//! frame's shapes before they are tessellated: each run of consecutive untextured shapes
//! under one clip (rectangles, lines, the plots' curves and grids) is tessellated here by
//! egui and drawn by [`FlatPipeline`], whose fragments are egui's vertex colours without
//! its texture sampling: the same pixels. Text and circles stay egui's.

use crate::render::flat::{FlatMesh, FlatPipeline};
use eframe::egui::{self, Shape, epaint};
use eframe::egui_wgpu;
use eframe::epaint::ClippedShape;

/// The egui plugin that draws each frame's untextured shapes by [`FlatPipeline`].
struct UntexturedShapes;

impl egui::Plugin for UntexturedShapes {
    fn debug_name(&self) -> &'static str {
        "tiedarch untextured shapes"
    }

    fn output_hook(&mut self, ctx: &egui::Context, output: &mut egui::FullOutput) {
        let shapes = std::mem::take(&mut output.shapes);
        output.shapes = flat_runs(ctx, shapes, output.pixels_per_point);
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

/// Registers the flat pipeline and the plugin; false without wgpu (egui then draws every
/// shape itself).
pub fn install(cc: &eframe::CreationContext<'_>) -> bool {
    let Some(rs) = cc.wgpu_render_state.as_ref() else {
        return false;
    };
    let pipeline = FlatPipeline::new(&rs.device, rs.target_format);
    rs.renderer.write().callback_resources.insert(pipeline);
    cc.egui_ctx.add_plugin(UntexturedShapes);
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use eframe::egui::{Color32, Rect};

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
}
