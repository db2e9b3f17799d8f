//! The 3D view inside egui: input handling for the orbit camera, the egui-wgpu paint
//! callback that renders the frame's triangles with [`MembersPipeline`] (into its own
//! target with depth and MSAA, in `prepare`) and copies them into egui's pass (in
//! `paint`), the colour legend and the banners.

use crate::render::camera::OrbitCamera;
use crate::render::pipeline::{MembersPipeline, window_sample_count};
use crate::render::scene::{ColourMap, Frame, Legend};
use eframe::egui;
use eframe::egui_wgpu;
use std::sync::Arc;

/// One frame's draw call for the paint callback.
pub struct MembersCallback {
    /// The triangles (shared, immutable).
    pub frame: Arc<Frame>,
    /// World-to-clip.
    pub view_proj: glam::Mat4,
    /// Viewport size in physical pixels.
    pub viewport_px: [f32; 2],
}

impl egui_wgpu::CallbackTrait for MembersCallback {
    fn prepare(
        &self,
        device: &eframe::wgpu::Device,
        queue: &eframe::wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        encoder: &mut eframe::wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<eframe::wgpu::CommandBuffer> {
        if let Some(p) = resources.get_mut::<MembersPipeline>() {
            let size = self.viewport_px.map(|v| v.round().max(1.0) as u32);
            p.render(device, queue, encoder, &self.frame, self.view_proj, size);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut eframe::wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(p) = resources.get::<MembersPipeline>() {
            p.paint(pass);
        }
    }
}

/// Registers the pipeline in the renderer's callback resources; false without wgpu.
pub fn install(cc: &eframe::CreationContext<'_>) -> bool {
    let Some(rs) = cc.wgpu_render_state.as_ref() else {
        return false;
    };
    let samples = window_sample_count(&rs.adapter, rs.target_format);
    let pipeline = MembersPipeline::new(&rs.device, rs.target_format, samples);
    rs.renderer.write().callback_resources.insert(pipeline);
    true
}

/// Lays out the 3D view in `rect`-filling space: camera input, the paint callback, the
/// legend. Returns the response of the view's area.
pub fn view_ui(
    ui: &mut egui::Ui,
    camera: &mut OrbitCamera,
    frame: Arc<Frame>,
    legend: Option<&Legend>,
    key: &[(String, egui::Color32)],
    caption: &str,
    gpu: bool,
) -> egui::Response {
    // The caption's line under the view (none left in a window shorter than the panels).
    let size = (ui.available_size() - egui::vec2(0.0, 20.0)).max(egui::Vec2::ZERO);
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
    if response.dragged_by(egui::PointerButton::Primary) {
        let d = response.drag_delta();
        camera.orbit(d.x, d.y);
    }
    if response.dragged_by(egui::PointerButton::Secondary)
        || response.dragged_by(egui::PointerButton::Middle)
    {
        let d = response.drag_delta();
        camera.pan(d.x, d.y, rect.height());
    }
    if response.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            camera.zoom(scroll / 50.0);
        }
    }
    let painter = ui.painter_at(rect);
    if gpu {
        // The callback's image covers the rectangle (its own target, cleared to the
        // background): no fill under it.
        let ppp = ui.ctx().pixels_per_point();
        let callback = MembersCallback {
            frame,
            view_proj: camera.view_proj(rect.width() / rect.height().max(1.0)),
            viewport_px: [rect.width() * ppp, rect.height() * ppp],
        };
        painter.add(egui_wgpu::Callback::new_paint_callback(rect, callback));
    } else {
        painter.rect_filled(rect, 0.0, super::style::VIEW_BACKGROUND);
        painter.text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            "no wgpu renderer: the 3D view is unavailable",
            egui::FontId::proportional(14.0),
            egui::Color32::LIGHT_RED,
        );
    }
    if let Some(l) = legend {
        legend_ui(&painter, rect, l);
    }
    key_ui(&painter, rect, key);
    ui.small(caption);
    response
}

/// Names the comparison girders' colours and the arrows at the top left of the view.
fn key_ui(painter: &egui::Painter, rect: egui::Rect, key: &[(String, egui::Color32)]) {
    if key.is_empty() {
        return;
    }
    let font = egui::FontId::proportional(12.0);
    let (w, row) = (230.0, 17.0);
    // Top left, clear of the colour legend (bottom right) and of the browser's window
    // (top right on the web).
    let origin = egui::pos2(rect.left() + 20.0, rect.top() + 14.0);
    let bg = egui::Rect::from_min_size(
        origin - egui::vec2(8.0, 6.0),
        egui::vec2(w + 16.0, row * key.len() as f32 + 12.0),
    );
    painter.rect_filled(bg, 4.0, egui::Color32::from_black_alpha(160));
    for (k, (name, colour)) in key.iter().enumerate() {
        let y = origin.y + row * k as f32 + row / 2.0;
        painter.line_segment(
            [egui::pos2(origin.x, y), egui::pos2(origin.x + 22.0, y)],
            egui::Stroke::new(3.0, *colour),
        );
        painter.text(
            egui::pos2(origin.x + 30.0, y),
            egui::Align2::LEFT_CENTER,
            name,
            font.clone(),
            egui::Color32::WHITE,
        );
    }
}

/// Draws the colour legend at the bottom right of the view, in physical units.
fn legend_ui(painter: &egui::Painter, rect: egui::Rect, legend: &Legend) {
    let w = 220.0;
    let h = 14.0;
    let origin = egui::pos2(rect.right() - w - 20.0, rect.bottom() - 46.0);
    let bg = egui::Rect::from_min_size(origin - egui::vec2(8.0, 22.0), egui::vec2(w + 16.0, 60.0));
    painter.rect_filled(bg, 4.0, egui::Color32::from_black_alpha(160));
    painter.text(
        origin - egui::vec2(0.0, 4.0),
        egui::Align2::LEFT_BOTTOM,
        &legend.label,
        egui::FontId::proportional(12.0),
        egui::Color32::WHITE,
    );
    let n = 32;
    for k in 0..n {
        let t0 = k as f32 / n as f32;
        let v = legend.min + (legend.max - legend.min) * (t0 as f64 + 0.5 / n as f64);
        let c = legend.colour(v);
        let r = egui::Rect::from_min_size(
            origin + egui::vec2(t0 * w, 0.0),
            egui::vec2(w / n as f32 + 0.5, h),
        );
        painter.rect_filled(r, 0.0, super::style::rgb32(c));
    }
    let label = |v: f64| {
        if v.abs() >= 1000.0 {
            format!("{v:.0}")
        } else {
            format!("{v:.3}")
        }
    };
    let y = origin.y + h + 2.0;
    painter.text(
        egui::pos2(origin.x, y),
        egui::Align2::LEFT_TOP,
        label(legend.min),
        egui::FontId::proportional(11.0),
        egui::Color32::WHITE,
    );
    if legend.map == ColourMap::Diverging {
        painter.text(
            egui::pos2(origin.x + w / 2.0, y),
            egui::Align2::CENTER_TOP,
            "0",
            egui::FontId::proportional(11.0),
            egui::Color32::WHITE,
        );
    }
    painter.text(
        egui::pos2(origin.x + w, y),
        egui::Align2::RIGHT_TOP,
        label(legend.max),
        egui::FontId::proportional(11.0),
        egui::Color32::WHITE,
    );
}
