//! The browser build (wasm32): starts the app on the page's canvas (`web/index.html`) and
//! adds what only the page needs: open a scenario TOML from disk (the same parser as the
//! command line), download the run's history as CSV (the same writer as `tiedarch run
//! --history`) and the view as PNG, and a small status in the DOM for scripts
//! (`#tiedarch-status`: frames, status, steps/s, the DAF curves' passages done, time to
//! the first frame, the Play button's position, the frame's split between the solver,
//! the UI and painting). URL switches: `?gl` forces WebGL2 (else WebGPU where the browser
//! has it, with eframe's fallback to WebGL2), `?paused` starts without playing,
//! `?curves=off` computes no DAF curves, `?rate=R` starts at a playback rate of R
//! simulated s per s (the e2e test plays at the slider's top, 10, to measure the solver).
//!
//! There are no threads on wasm: the solver runs inside the frames
//! ([`super::solver::SolverHandle::pump`]).

use super::solver::{Command, RunStatus, Snapshot};
use super::{AppOptions, TiedArchApp};
use crate::bridge::responses::history_csv;
use crate::scenario::Scenario;
use eframe::egui;
use std::cell::RefCell;
use std::rc::Rc;
use std::sync::{Arc, Mutex};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

/// Ids of the page's elements.
const CANVAS_ID: &str = "tiedarch-canvas";
const LOADING_ID: &str = "tiedarch-loading";
const STATUS_ID: &str = "tiedarch-status";
const FILE_ID: &str = "tiedarch-file";

/// A file read from the file input: its name and text (or why it could not be read).
type Loaded = Rc<RefCell<Option<(String, Result<String, String>)>>>;

/// The page's state, beside the app (one thread, so thread-local).
#[derive(Default)]
struct WebState {
    frames: u64,
    backend: String,
    loaded: Loaded,
    listening: bool,
    message: Option<(bool, String)>,
    screenshot: Arc<Mutex<Option<Arc<egui::ColorImage>>>>,
    scenario_name: String,
    /// The longest frame's command handling so far (building a bridge), ms.
    longest_build: f32,
}

thread_local! {
    static STATE: RefCell<WebState> = RefCell::new(WebState::default());
}

fn document() -> Option<web_sys::Document> {
    web_sys::window()?.document()
}

/// The URL's `flag` or `flag=value` switch: None without it, else its value ("" for a
/// bare flag).
fn query_value(flag: &str) -> Option<String> {
    let search = web_sys::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    search.trim_start_matches('?').split('&').find_map(|p| {
        let (name, value) = p.split_once('=').unwrap_or((p, ""));
        (name == flag).then(|| value.to_owned())
    })
}

fn query_has(flag: &str) -> bool {
    query_value(flag).is_some()
}

fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

fn set_loading(text: &str) {
    if let Some(e) = document().and_then(|d| d.get_element_by_id(LOADING_ID)) {
        e.set_text_content(Some(text));
    }
}

/// Starts the visualiser on the page's canvas; returns at once (the browser drives it).
pub fn start() {
    wasm_bindgen_futures::spawn_local(async {
        let Some(canvas) = document()
            .and_then(|d| d.get_element_by_id(CANVAS_ID))
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            set_loading(&format!("No <canvas id=\"{CANVAS_ID}\"> on the page."));
            return;
        };
        // Undithered, as the window (`app::run_native`).
        let mut options = eframe::WebOptions {
            dithering: false,
            ..Default::default()
        };
        if query_has("gl")
            && let eframe::egui_wgpu::WgpuSetup::CreateNew(setup) =
                &mut options.wgpu_options.wgpu_setup
        {
            setup.instance_descriptor.backends = eframe::wgpu::Backends::GL;
        }
        let paused = query_has("paused");
        let curves = query_value("curves").is_none_or(|v| v != "off");
        let rate = query_value("rate").and_then(|r| r.parse::<f64>().ok());
        let started = eframe::WebRunner::new()
            .start(
                canvas,
                options,
                Box::new(move |cc| {
                    let backend = cc.wgpu_render_state.as_ref().map_or_else(
                        || "none".to_owned(),
                        |rs| format!("{:?}", rs.adapter.get_info().backend),
                    );
                    STATE.with_borrow_mut(|s| s.backend = backend);
                    cc.egui_ctx.set_fonts(super::fonts::page_fonts());
                    let mut options = AppOptions::paper_300()?;
                    options.autoplay = !paused;
                    options.curves = curves;
                    let mut app = TiedArchApp::new(cc, options)?;
                    if let Some(rate) = rate.filter(|r| r.is_finite() && *r > 0.0) {
                        app.playback_rate = rate;
                        app.solver.send(Command::SetPlaybackRate(rate));
                    }
                    Ok(Box::new(app) as Box<dyn eframe::App>)
                }),
            )
            .await;
        match started {
            Ok(()) => {
                if let Some(e) = document().and_then(|d| d.get_element_by_id(LOADING_ID)) {
                    e.remove();
                }
            }
            Err(e) => {
                let why = e.as_string().unwrap_or_else(|| format!("{e:?}"));
                set_loading(&format!("The visualiser could not start: {why}"));
                web_sys::console::error_1(&e);
            }
        }
    });
}

/// Calls the app back when the page's file input gets a file (once).
fn listen_for_files(ctx: &egui::Context, loaded: &Loaded) {
    let Some(input) = document()
        .and_then(|d| d.get_element_by_id(FILE_ID))
        .and_then(|e| e.dyn_into::<web_sys::HtmlInputElement>().ok())
    else {
        return;
    };
    let (ctx, loaded, target) = (ctx.clone(), Rc::clone(loaded), input.clone());
    let on_change = Closure::<dyn FnMut()>::new(move || {
        let Some(file) = target.files().and_then(|f| f.get(0)) else {
            return;
        };
        let name = file.name();
        let text = wasm_bindgen_futures::JsFuture::from(file.text());
        let (ctx, loaded, target) = (ctx.clone(), Rc::clone(&loaded), target.clone());
        wasm_bindgen_futures::spawn_local(async move {
            let read = text
                .await
                .map(|v| v.as_string().unwrap_or_default())
                .map_err(|e| format!("{e:?}"));
            *loaded.borrow_mut() = Some((name, read));
            // The same file again must fire `change` again.
            target.set_value("");
            ctx.request_repaint();
        });
    });
    input.set_onchange(Some(on_change.as_ref().unchecked_ref()));
    on_change.forget();
}

fn open_file_dialog() {
    if let Some(input) = document()
        .and_then(|d| d.get_element_by_id(FILE_ID))
        .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
    {
        input.click();
    }
}

/// Offers `bytes` as a download named `name`.
fn download(name: &str, bytes: &[u8], mime: &str) -> Result<(), JsValue> {
    let document = document().ok_or("no document")?;
    let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob)?;
    let a: web_sys::HtmlAnchorElement = document.create_element("a")?.dyn_into()?;
    a.set_href(&url);
    a.set_download(name);
    a.click();
    web_sys::Url::revoke_object_url(&url)
}

fn png_of(image: &egui::ColorImage) -> Result<Vec<u8>, String> {
    use image::ImageEncoder as _;
    let [w, h] = image.size;
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(
            image.as_raw(),
            w as u32,
            h as u32,
            image::ExtendedColorType::Rgba8,
        )
        .map_err(|e| e.to_string())?;
    Ok(out)
}

/// A file name from a scenario name.
fn file_stem(name: &str) -> String {
    let stem: String = name
        .rsplit(['/', '\\'])
        .next()
        .unwrap_or(name)
        .trim_end_matches(".toml")
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if stem.is_empty() {
        "tiedarch".into()
    } else {
        stem
    }
}

/// The page's part of a frame: the Browser window (play, open, downloads, messages), a
/// finished file read or screenshot, and the DOM status.
pub fn frame_ui(ui: &mut egui::Ui, app: &mut TiedArchApp, snap: &Snapshot) {
    let ctx = ui.ctx().clone();
    STATE.with_borrow_mut(|state| {
        state.frames += 1;
        if let Some(&ms) = app.stats.solver[0].recent.last() {
            state.longest_build = state.longest_build.max(ms);
        }
        if !state.listening {
            state.listening = true;
            listen_for_files(&ctx, &state.loaded);
            state.scenario_name = app.panel.scenario.name.clone();
        }
        let read = state.loaded.borrow_mut().take();
        if let Some((name, read)) = read {
            let parsed = read
                .and_then(|text| Scenario::from_toml(&name, &text, &[]).map_err(|e| e.to_string()));
            match parsed {
                Ok(scenario) => {
                    state.message = Some((false, format!("Loaded {name}.")));
                    state.scenario_name = name;
                    app.panel = super::panels::PanelState::new(&scenario);
                    app.solver.send(Command::LoadScenario(Box::new(scenario)));
                }
                Err(why) => state.message = Some((true, format!("{name}: {why}"))),
            }
        }
        let shot = state.screenshot.lock().ok().and_then(|mut s| s.take());
        if let Some(image) = shot {
            let name = format!("{}-view.png", file_stem(&state.scenario_name));
            state.message = Some(
                match png_of(&image)
                    .map(|png| download(&name, &png, "image/png").map_err(|e| format!("{e:?}")))
                {
                    Ok(Ok(())) => (false, format!("Saved {name}.")),
                    Ok(Err(e)) | Err(e) => (true, format!("PNG: {e}")),
                },
            );
        }
        // Where the buttons are, for scripts: Play, CSV, PNG.
        let mut rects = [None; 3];
        // Below the view's toolbar, over the view's top right: clear of the toolbar, the
        // key (top left) and the colour legend (bottom right).
        egui::Window::new("Browser")
            .anchor(egui::Align2::RIGHT_TOP, [-8.0, 100.0])
            .resizable(false)
            .collapsible(true)
            .show(&ctx, |ui| {
                ui.horizontal(|ui| {
                    let play = ui.button("▶ Play");
                    rects[0] = Some(play.rect);
                    if play.clicked() {
                        app.solver.send(Command::Play);
                    }
                    if ui.button("Pause").clicked() {
                        app.solver.send(Command::Pause);
                    }
                });
                ui.horizontal(|ui| {
                    if ui
                        .button("Open scenario…")
                        .on_hover_text("A scenario TOML file (see `tiedarch keys`)")
                        .clicked()
                    {
                        open_file_dialog();
                    }
                    let csv = ui
                        .button("CSV")
                        .on_hover_text("The run's time histories with the quasi-static reference");
                    rects[1] = Some(csv.rect);
                    if csv.clicked() {
                        let text = history_csv(&snap.history.samples(), &snap.reference.samples());
                        let name = format!("{}-history.csv", file_stem(&state.scenario_name));
                        state.message = Some(match download(&name, text.as_bytes(), "text/csv") {
                            Ok(()) => (false, format!("Saved {name}.")),
                            Err(e) => (true, format!("CSV: {e:?}")),
                        });
                    }
                    let png = ui.button("PNG").on_hover_text("The window as an image");
                    rects[2] = Some(png.rect);
                    if png.clicked() {
                        let slot = Arc::clone(&state.screenshot);
                        let wake = ctx.clone();
                        ctx.request_screenshot(move |image| {
                            if let Ok(mut s) = slot.lock() {
                                *s = Some(image);
                            }
                            wake.request_repaint();
                        });
                    }
                });
                ui.label(format!(
                    "{} · {:.0} solver steps/s in the page",
                    state.backend, snap.steps_per_second
                ));
                if let Some((error, text)) = &state.message {
                    let colour = if *error {
                        ui.visuals().error_fg_color
                    } else {
                        ui.visuals().weak_text_color()
                    };
                    ui.colored_label(colour, text);
                }
            });
        publish_status(state, snap, &app.stats, rects);
    });
}

/// Writes the state for scripts onto `#tiedarch-status` (data attributes), with the
/// rectangles of the Play, CSV and PNG buttons (CSS px from the canvas's corner) and the
/// frame's split, ms: `data-frame-interval-ms` (since the frame before), `-cpu-ms` (the
/// frame before's main-thread time as eframe measures it: the app's `ui`, tessellation,
/// painting), this frame's `-build-ms`, `-passage-ms`, `-curves-ms`, `-publish-ms` (the
/// in-frame solver) and `-ui-ms` (the rest of the app's `ui`: egui and the scene), and
/// `-paint-ms` (the frame before's tessellation and painting); the rest of the interval
/// waits for the browser (the GPU process rasterises apart from the page's thread).
/// `data-build-max-ms`: the longest bridge build so far (one frame).
fn publish_status(
    state: &WebState,
    snap: &Snapshot,
    stats: &super::FrameStats,
    buttons: [Option<egui::Rect>; 3],
) {
    let Some(e) = document().and_then(|d| d.get_element_by_id(STATUS_ID)) else {
        return;
    };
    let status = match &snap.status {
        RunStatus::Building => "building".to_owned(),
        RunStatus::Paused => "paused".to_owned(),
        RunStatus::Playing => "playing".to_owned(),
        RunStatus::Finished => "finished".to_owned(),
        RunStatus::Diverged { .. } => "diverged".to_owned(),
        RunStatus::Rejected(why) => format!("rejected: {why}"),
    };
    let set = |k: &str, v: &str| {
        let _ = e.set_attribute(k, v);
    };
    if state.frames == 1 {
        set("data-first-frame-ms", &format!("{:.0}", now_ms()));
    }
    set("data-frames", &state.frames.to_string());
    set("data-now-ms", &format!("{:.1}", now_ms()));
    set("data-status", &status);
    set("data-backend", &state.backend);
    set("data-time", &format!("{:.4}", snap.time));
    set("data-steps", &snap.history.t.len().to_string());
    set(
        "data-steps-per-second",
        &format!("{:.1}", snap.steps_per_second),
    );
    let (done, total) = snap.curve_progress.map_or((0, 0), |p| (p.done, p.total));
    set("data-curves-done", &done.to_string());
    set("data-curves-total", &total.to_string());
    set("data-curve-points", &snap.daf_curve.len().to_string());
    set(
        "data-message",
        state.message.as_ref().map_or("", |(_, m)| m.as_str()),
    );
    let last = |t: &super::Timing| t.recent.last().copied().unwrap_or(0.0);
    let [build, passage, curves, publish] = stats.solver.each_ref().map(last);
    let (ui, cpu) = (last(&stats.ui), last(&stats.frame));
    for (key, ms) in [
        ("interval", last(&stats.interval)),
        ("cpu", cpu),
        ("build", build),
        ("passage", passage),
        ("curves", curves),
        ("publish", publish),
        ("ui", (ui - build - passage - curves - publish).max(0.0)),
        ("paint", (cpu - ui).max(0.0)),
    ] {
        set(&format!("data-frame-{key}-ms"), &format!("{ms:.2}"));
    }
    set("data-build-max-ms", &format!("{:.0}", state.longest_build));
    for (key, rect) in ["data-play", "data-csv", "data-png"]
        .into_iter()
        .zip(buttons)
    {
        let Some(r) = rect else {
            continue;
        };
        set(
            key,
            &format!(
                "{:.1},{:.1},{:.1},{:.1}",
                r.min.x,
                r.min.y,
                r.width(),
                r.height()
            ),
        );
    }
}
