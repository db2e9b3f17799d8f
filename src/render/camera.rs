//! The orbit camera: a target point, two angles and a distance, turned into a
//! world-to-clip matrix with glam (right-handed, depth 0..1 as wgpu wants, X3 up).

use glam::{Mat4, Vec3};

/// A preset view direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewPreset {
    /// Side elevation: looking along +X2 at the X1–X3 plane, orthographic.
    Elevation,
    /// Plan: looking down −X3, orthographic.
    Plan,
    /// An oblique perspective view.
    Perspective,
}

impl ViewPreset {
    /// Every preset, in the order of the buttons.
    pub const ALL: [Self; 3] = [Self::Elevation, Self::Plan, Self::Perspective];

    /// The button label.
    pub fn label(self) -> &'static str {
        match self {
            Self::Elevation => "Elevation",
            Self::Plan => "Plan",
            Self::Perspective => "3D",
        }
    }
}

/// Orbit camera around `target`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitCamera {
    /// The point looked at, m (world X1, X2, X3).
    pub target: Vec3,
    /// Azimuth about X3, radians (−π/2 looks along +X2).
    pub yaw: f32,
    /// Elevation above the X1–X2 plane, radians.
    pub pitch: f32,
    /// Distance from the target, m.
    pub distance: f32,
    /// Vertical field of view, radians (also sets the orthographic extent).
    pub fov_y: f32,
    /// Orthographic instead of perspective projection.
    pub orthographic: bool,
    /// The span the presets frame, m.
    pub span: f32,
    /// The height the presets frame, m.
    pub height: f32,
}

impl OrbitCamera {
    /// A camera framing a bridge of the given span and height in the 3D preset.
    pub fn framing(span: f32, height: f32) -> Self {
        let mut c = Self {
            target: Vec3::ZERO,
            yaw: 0.0,
            pitch: 0.0,
            distance: 1.0,
            fov_y: 30f32.to_radians(),
            orthographic: false,
            span: span.max(1.0),
            height: height.max(0.0),
        };
        c.apply(ViewPreset::Perspective);
        c
    }

    /// Moves to a preset view of the whole bridge.
    pub fn apply(&mut self, preset: ViewPreset) {
        self.target = Vec3::new(0.5 * self.span, 0.0, 0.3 * self.height);
        let fit = 0.5 * self.span / (0.5 * self.fov_y).tan();
        match preset {
            ViewPreset::Elevation => {
                self.yaw = -std::f32::consts::FRAC_PI_2;
                self.pitch = 0.0;
                self.distance = fit;
                self.orthographic = true;
            }
            ViewPreset::Plan => {
                self.yaw = -std::f32::consts::FRAC_PI_2;
                self.pitch = 89.9f32.to_radians();
                self.distance = fit;
                self.target.z = 0.0;
                self.orthographic = true;
            }
            ViewPreset::Perspective => {
                self.yaw = -65f32.to_radians();
                self.pitch = 22f32.to_radians();
                self.distance = 0.68 * fit;
                self.orthographic = false;
            }
        }
    }

    /// A close perspective view of the deck at X1 = `x1` from the side and a little above
    /// (the camera that follows the load).
    pub fn close_up(&mut self, x1: f32) {
        let fit = 0.5 * self.span / (0.5 * self.fov_y).tan();
        self.yaw = -70f32.to_radians();
        self.pitch = 16f32.to_radians();
        self.distance = 0.3 * fit;
        self.orthographic = false;
        self.follow(x1);
    }

    /// Moves the target along the deck to X1 = `x1` (kept on the span), the view's
    /// direction and distance unchanged.
    pub fn follow(&mut self, x1: f32) {
        if x1.is_finite() {
            self.target.x = x1.clamp(0.0, self.span);
            self.target.z = 0.1 * self.height;
        }
    }

    /// The eye position.
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(cp * cy, cp * sy, sp)
    }

    /// Rotates by a drag of `(dx, dy)` pixels.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx * 0.006;
        let limit = 89.9f32.to_radians();
        self.pitch = (self.pitch + dy * 0.006).clamp(-limit, limit);
        self.orthographic = false;
    }

    /// Moves the target by a drag of `(dx, dy)` pixels in a view `height_px` tall.
    pub fn pan(&mut self, dx: f32, dy: f32, height_px: f32) {
        let forward = (self.target - self.eye()).normalize_or_zero();
        let right = forward.cross(Vec3::Z).normalize_or(Vec3::X);
        let up = right.cross(forward);
        let metres_per_px = 2.0 * self.distance * (0.5 * self.fov_y).tan() / height_px.max(1.0);
        self.target += (-dx * right + dy * up) * metres_per_px;
    }

    /// Zooms by `steps` (positive: closer).
    pub fn zoom(&mut self, steps: f32) {
        self.distance = (self.distance * (-0.15 * steps).exp()).clamp(1.0, 1e5);
    }

    /// World-to-clip matrix for a viewport of the given aspect ratio (width / height).
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let eye = self.eye();
        let view = glam::camera::rh::view::look_at_mat4(eye, self.target, Vec3::Z);
        let near = (self.distance * 0.01).max(0.05);
        let far = self.distance * 10.0 + self.span * 4.0;
        let proj = if self.orthographic {
            let h = self.distance * (0.5 * self.fov_y).tan();
            glam::camera::rh::proj::directx::orthographic(-h * aspect, h * aspect, -h, h, near, far)
        } else {
            glam::camera::rh::proj::directx::perspective(self.fov_y, aspect, near, far)
        };
        proj * view
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_projects_to_the_centre_in_every_preset() {
        let mut c = OrbitCamera::framing(300.0, 60.0);
        for p in ViewPreset::ALL {
            c.apply(p);
            let clip = c.view_proj(16.0 / 9.0) * c.target.extend(1.0);
            let ndc = clip.truncate() / clip.w;
            assert!(ndc.x.abs() < 1e-4 && ndc.y.abs() < 1e-4, "{p:?}: {ndc:?}");
            assert!((0.0..1.0).contains(&ndc.z), "{p:?}: depth {}", ndc.z);
        }
    }

    #[test]
    fn elevation_keeps_x3_up_on_screen() {
        let mut c = OrbitCamera::framing(300.0, 60.0);
        c.apply(ViewPreset::Elevation);
        let m = c.view_proj(2.0);
        let low = m * glam::Vec4::new(150.0, 0.0, 0.0, 1.0);
        let high = m * glam::Vec4::new(150.0, 0.0, 60.0, 1.0);
        assert!(high.y / high.w > low.y / low.w);
        let left = m * glam::Vec4::new(0.0, 0.0, 0.0, 1.0);
        let right = m * glam::Vec4::new(300.0, 0.0, 0.0, 1.0);
        assert!(right.x / right.w > left.x / left.w, "X1 runs to the right");
    }
}
