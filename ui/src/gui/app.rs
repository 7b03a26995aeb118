//! `GuiApp`: the window's state (the shared [`App`] model plus the window's own panels) and the one
//! function that draws a frame and takes its input, [`GuiApp::ui`].

use std::time::Duration;

use egui::RichText;
use siloscope_solvers::scene::{Resolution, Scene, preset_catalogue, preset_names, resolve_preset};
use siloscope_solvers::snapshot::{Rung, Stage};

use super::plots;
use super::silo_view::SiloView;
use super::whatif::WhatIf;
use crate::keymap::{self, Intent, KEYMAP, Key};
use crate::model::labels::{level_label, rate_label, stiffness_label};
use crate::model::pace::pace_label;
use crate::model::{Model, RUNGS};
use siloscope_solvers::scene::silo_edit::{self, SiloValue};
use siloscope_solvers::scene::solid_edit::{self, BULK_SOLIDS};

/// The right-hand panel's tabs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tab {
    /// Wall pressure, wall shear and mass out of the running case.
    Live,
    /// The insert-height sweep.
    WhatIf,
}

/// The window's state.
pub struct GuiApp {
    /// Scene, analytic curves, rung, engine: the model both front ends edit the same way.
    pub model: Model,
    pub tab: Tab,
    pub silo: SiloView,
    pub whatif: WhatIf,
    /// The presets with their one-line descriptions (read once).
    presets: Vec<(String, String)>,
    /// Dark theme (the default) or light (for a projector in a bright room).
    pub dark: bool,
    /// egui's zoom factor, 0.5–3 (the projector's big type).
    pub zoom: f32,
    /// Frames drawn.
    pub frames: u64,
    /// Frames that found a new update from the engine.
    pub updates: u64,
    /// The keys window is open (`?`).
    pub show_keys: bool,
    /// The presets window is open (`p`).
    pub show_presets: bool,
}

impl GuiApp {
    /// The window on `scene` and `rung`, its engine started.
    pub fn new(scene: Scene, rung: Rung) -> GuiApp {
        GuiApp::with_model(Model::new(scene, rung))
    }

    /// The window around an existing model (tests give one with a chosen solver factory).
    pub fn with_model(model: Model) -> GuiApp {
        let presets = preset_catalogue().iter().map(|(n, d)| (n.to_string(), d.clone())).collect();
        GuiApp {
            whatif: WhatIf::for_scene(&model.scene),
            model,
            tab: Tab::Live,
            silo: SiloView::default(),
            presets,
            dark: true,
            zoom: 1.0,
            frames: 0,
            updates: 0,
            show_keys: false,
            show_presets: false,
        }
    }

    /// Draws one frame into `ui` and applies its input.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        self.frames += 1;
        if self.model.poll_engine() {
            self.updates += 1;
        }
        self.whatif.poll();
        self.keys(ui);
        let ctx = ui.ctx().clone();
        ctx.set_visuals(if self.dark { egui::Visuals::dark() } else { egui::Visuals::light() });
        if (ctx.zoom_factor() - self.zoom).abs() > 1e-3 {
            ctx.set_zoom_factor(self.zoom);
        }
        egui::Panel::top("top bar").show(ui, |ui| self.top_bar(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status(ui));
        egui::Panel::left("controls").resizable(true).default_size(250.0).show(ui, |ui| self.controls(ui));
        // the plots draw no ground of their own (`plots::live`): the panel's is theirs
        let ground = ui.visuals().extreme_bg_color;
        let plots_frame = egui::Frame::side_top_panel(ui.style()).fill(ground);
        egui::Panel::right("plots").resizable(true).default_size(460.0).frame(plots_frame).show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.selectable_value(&mut self.tab, Tab::Live, "live");
                ui.selectable_value(&mut self.tab, Tab::WhatIf, "what-if");
            });
            ui.separator();
            match self.tab {
                Tab::Live => plots::live(ui, &self.model),
                Tab::WhatIf => self.whatif.ui(ui, &self.model.scene, self.model.reference.as_ref()),
            }
        });
        // the silo view's dark ground is the panel's own fill: a second full-area fill costs
        // a software renderer as much as the rest of the frame
        egui::CentralPanel::default()
            .frame(egui::Frame::central_panel(ui.style()).fill(ground))
            .show(ui, |ui| self.silo.ui(ui, &mut self.model));
        self.key_windows(&ctx);

        // A running engine asks for a frame with each snapshot it sends (`App::wake_on_update`);
        // the slow poll here only backs that up, and the what-if sweep, which sends nothing, is
        // polled at 10 Hz. Nothing running, no frames until input.
        let running =
            self.model.current_update().is_some_and(|u| !u.paused && u.snapshot.stage != Stage::Done);
        if self.whatif.running() {
            ctx.request_repaint_after(Duration::from_millis(100));
        } else if running {
            ctx.request_repaint_after(Duration::from_millis(250));
        }
    }

    /// The keys of the key table (`keymap::KEYMAP`, the terminal's), when no text field has the
    /// focus: the model applies what it can, the window the rest (its keys and presets windows,
    /// its what-if tab, closing).
    fn keys(&mut self, ui: &egui::Ui) {
        if ui.ctx().memory(|m| m.focused().is_some()) {
            return;
        }
        let intents: Vec<Intent> = ui.input(|i| {
            i.events.iter().filter_map(key_of).filter_map(|(k, shift)| keymap::intent(k, shift)).collect()
        });
        for intent in intents {
            if self.model.apply(intent) {
                continue;
            }
            match intent {
                Intent::Help => self.show_keys = !self.show_keys,
                Intent::PickPreset => self.show_presets = !self.show_presets,
                Intent::Quit => ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close),
                // the terminal's what-if table is the window's what-if tab: `w` switches to it and
                // back, `W` runs its sweep
                Intent::ToggleWhatIf => {
                    self.tab = if self.tab == Tab::WhatIf { Tab::Live } else { Tab::WhatIf };
                }
                Intent::RunWhatIf => {
                    self.tab = Tab::WhatIf;
                    self.whatif.start(&self.model.scene);
                }
                _ => {}
            }
        }
    }

    /// The keys window (`?`) and the presets window (`p`), when open.
    fn key_windows(&mut self, ctx: &egui::Context) {
        egui::Window::new("keys").open(&mut self.show_keys).resizable(false).show(ctx, |ui| {
            egui::Grid::new("key table").striped(true).show(ui, |ui| {
                for b in KEYMAP.iter().filter(|b| !b.label.is_empty()) {
                    ui.monospace(b.label);
                    ui.label(b.help);
                    ui.end_row();
                }
            });
        });
        let mut pick = None;
        egui::Window::new("presets").open(&mut self.show_presets).resizable(false).show(ctx, |ui| {
            for (name, description) in &self.presets {
                if ui
                    .selectable_label(*name == self.model.scene.name, name)
                    .on_hover_text(description)
                    .clicked()
                {
                    pick = Some(name.clone());
                }
            }
        });
        if let Some(name) = pick {
            self.show_presets = false;
            self.load_preset(&name);
        }
    }

    fn top_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.label(RichText::new("siloscope").strong());
            let current = self.model.scene.name.clone();
            let mut pick = None;
            egui::ComboBox::from_label("preset").selected_text(&current).width(200.0).show_ui(ui, |ui| {
                for (name, description) in &self.presets {
                    if ui.selectable_label(*name == current, name).on_hover_text(description).clicked() {
                        pick = Some(name.clone());
                    }
                }
            });
            if let Some(name) = pick {
                self.load_preset(&name);
            }
            ui.separator();
            for rung in RUNGS {
                if ui.selectable_label(self.model.rung == rung, rung.name()).clicked()
                    && self.model.rung != rung
                {
                    self.model.apply(Intent::SetRung(rung));
                }
            }
            let mut side_by_side = self.model.companion.is_some();
            if ui
                .toggle_value(&mut side_by_side, "fem | dem")
                .on_hover_text("the continuum and the particles side by side on this scene (c)")
                .changed()
            {
                self.model.apply(Intent::ToggleCompare);
            }
            let mut res = self.model.scene.numerics.resolution;
            egui::ComboBox::from_label("resolution")
                .selected_text(format!("{res:?}").to_lowercase())
                .show_ui(ui, |ui| {
                    for r in [Resolution::Live, Resolution::Coarse, Resolution::Medium, Resolution::Fine] {
                        ui.selectable_value(&mut res, r, format!("{r:?}").to_lowercase());
                    }
                });
            if res != self.model.scene.numerics.resolution {
                self.model.apply(Intent::SetResolution(res));
            }
            ui.separator();
            if ui.button(if self.model.paused { "resume" } else { "pause" }).clicked() {
                self.model.apply(Intent::TogglePause);
            }
            if ui.button("restart").clicked() {
                self.model.apply(Intent::Restart);
            }
            if self.model.reference_dir.is_some()
                && ui.button("reload reference").on_hover_text("read the --reference folder again").clicked()
            {
                self.model.apply(Intent::ReloadReference);
            }
            ui.separator();
            if ui.button("A-").on_hover_text("smaller type").clicked() {
                self.zoom = (self.zoom / 1.2).max(0.5);
            }
            if ui.button("A+").on_hover_text("bigger type (projector)").clicked() {
                self.zoom = (self.zoom * 1.2).min(3.0);
            }
            if ui.button(if self.dark { "light" } else { "dark" }).clicked() {
                self.dark = !self.dark;
            }
        });
    }

    /// Loads a preset; one that fails shows its one-line error and keeps the scene shown.
    pub fn load_preset(&mut self, name: &str) {
        match preset_names().iter().position(|n| *n == name) {
            Some(i) => {
                self.model.apply(Intent::LoadPreset(i));
            }
            // a name that is not a preset: the model says why it could not load it
            None => self.model.load_preset(name),
        }
        if self.model.scene.name == name || resolve_preset(name).is_ok() {
            self.whatif = WhatIf::for_scene(&self.model.scene);
        }
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        ui.heading("insert");
        let mut on = self.model.scene.geometry.insert.is_some();
        if ui.checkbox(&mut on, "insert in the silo").changed() {
            self.model.apply(Intent::ToggleInsert);
        }
        if let Some(ins) = self.model.scene.geometry.insert.clone() {
            let (lo, hi) = self.model.height_range();
            let mut h = ins.height_m;
            if lo.is_finite()
                && hi > lo
                && ui.add(egui::Slider::new(&mut h, lo..=hi).text("height [m]").fixed_decimals(3)).changed()
            {
                self.model.apply(Intent::SetInsertHeight(h));
            }
            let (dlo, dhi) = self.model.diameter_range();
            let mut d = ins.diameter_m;
            if ui.add(egui::Slider::new(&mut d, dlo..=dhi).text("diameter [m]").fixed_decimals(3)).changed() {
                self.model.apply(Intent::SetInsertDiameter(d));
            }
            let mut a = ins.top_angle_deg;
            if ui
                .add(egui::Slider::new(&mut a, 10.0..=80.0).text("top angle [°]").fixed_decimals(0))
                .changed()
            {
                self.model.apply(Intent::SetInsertAngle(a));
            }
            ui.small("drag the insert in the silo; its rim handle sets the diameter");
        }
        ui.separator();
        ui.heading("scene");
        let s = &self.model.scene;
        let g = &s.geometry;
        ui.label(&s.description);
        egui::Grid::new("facts").num_columns(2).show(ui, |ui| {
            let mut row = |k: &str, v: String| {
                ui.label(k);
                ui.label(v);
                ui.end_row();
            };
            row("diameter", format!("{:.3} m", g.diameter()));
            row("cylinder", format!("{:.3} m", g.cylinder_height_m));
            row("φ", format!("{:.1}°", s.bulk.friction_angle_deg));
            row("flow", format!("{:?}", self.model.curves.flow_pattern).to_lowercase());
            row("Beverloo", format!("{:.3} kg/s", self.model.curves.beverloo_kg_s));
        });
        ui.separator();
        ui.heading("silo");
        let mut flat = self.model.scene.geometry.hopper_half_angle().is_none();
        if ui.checkbox(&mut flat, "flat floor").on_hover_text("a flat floor or a hopper (b)").changed() {
            self.model.apply(Intent::SetFlatFloor(flat));
        }
        let shown = solid_edit::bulk_solid_of(&self.model.scene);
        let mut pick = None;
        egui::ComboBox::from_label("bulk solid")
            .selected_text(shown.map_or("the scene's own", |s| s.name))
            .show_ui(ui, |ui| {
                for (i, solid) in BULK_SOLIDS.into_iter().enumerate() {
                    if ui
                        .selectable_label(shown == Some(solid), solid.name)
                        .on_hover_text(solid.source)
                        .clicked()
                    {
                        pick = Some(i);
                    }
                }
            });
        if let Some(solid) = pick {
            self.model.apply(Intent::SetBulkSolid(solid));
        }
        // each within the range where the scene stays valid (`scene::silo_edit`); a change
        // redraws the analytic curves at once and restarts the run
        for v in SiloValue::ALL {
            let (Some(mut x), Some((lo, hi))) =
                (silo_edit::value(&self.model.scene, v), silo_edit::range(&self.model.scene, v))
            else {
                continue;
            };
            let decimals = match v {
                SiloValue::HopperHalfAngle => 1,
                SiloValue::WallFrictionFilling | SiloValue::WallFrictionDischarge => 2,
                _ => 3,
            };
            // shown rounded, kept exact (a slider with fixed decimals rounds the value itself,
            // undoing a key's step)
            let slider = egui::Slider::new(&mut x, lo..=hi)
                .text(v.label())
                .custom_formatter(move |x, _| format!("{x:.decimals$}"));
            if ui.add(slider).changed() {
                self.model.apply(Intent::SetSilo(v, x));
            }
        }
        ui.small("the particles' solid and wall friction are their own (particles.*)");
        if let Some(note) = &self.model.note {
            ui.separator();
            ui.colored_label(ui.visuals().warn_fg_color, note);
        }
    }

    fn status(&mut self, ui: &mut egui::Ui) {
        let model = &self.model;
        let companion = model.companion.as_ref().map(|c| (c.rung, model.companion_update(), &c.pace));
        let rows = std::iter::once((model.rung, model.current_update(), &model.pace)).chain(companion);
        for (i, (rung, update, pace)) in rows.enumerate() {
            ui.horizontal_wrapped(|ui| {
                if i == 0 {
                    ui.label(format!("{} · {}", model.scene.name, rung.name()));
                } else {
                    ui.label(format!("beside it · {}", rung.name()));
                }
                run_status(ui, model, update, pace);
            });
        }
        let warnings: Vec<String> = std::iter::once(model.current_update())
            .chain(model.companion.as_ref().map(|_| model.companion_update()))
            .flatten()
            .flat_map(|u| {
                let prefix =
                    if model.companion.is_some() { format!("{}: ", u.rung.name()) } else { String::new() };
                u.snapshot.warnings.iter().map(move |w| format!("{prefix}{w}"))
            })
            .collect();
        if !warnings.is_empty() {
            egui::CollapsingHeader::new(format!("{} warnings", warnings.len())).show(ui, |ui| {
                for w in &warnings {
                    ui.label(w);
                }
            });
        }
    }
}

/// One run's figures on the status bar: its stage, time, mass out, steps per second, time step,
/// pace and the labels that say what it gives up.
fn run_status(
    ui: &mut egui::Ui,
    model: &Model,
    update: Option<&siloscope_solvers::engine::Update>,
    pace: &crate::model::Pace,
) {
    match update {
        Some(u) if u.starting => {
            ui.label("starting…");
        }
        Some(u) if u.rung == Rung::Analytic => {
            ui.label("closed form: the curves follow every change at once");
        }
        Some(u) => {
            let s = &u.snapshot;
            ui.label(format!(
                "{} · t = {:.2} s · {:.1} % out · {:.0} steps/s · Δt = {:.2e} s",
                s.stage.name(),
                s.time_s,
                100.0 * s.discharged_fraction,
                s.steps_per_s,
                s.time_step_s
            ));
            if let Some(r) = pace.ratio() {
                ui.label(format!("· {}", pace_label(r)));
            }
            if let Some(label) = stiffness_label(s) {
                ui.colored_label(ui.visuals().warn_fg_color, format!("· {label}"));
            }
            if let Some(label) = level_label(u.rung, &model.scene, s, true) {
                ui.colored_label(ui.visuals().warn_fg_color, format!("· {label}"));
            }
            if let Some((label, imposed)) = rate_label(u.rung, &model.scene) {
                if imposed {
                    ui.colored_label(ui.visuals().warn_fg_color, format!("· {label}"));
                } else {
                    ui.label(format!("· {label}"));
                }
            }
            if let Some(load) = s.metrics.insert_load_n() {
                ui.label(format!("· insert load {load:.1} N"));
            }
            if u.paused {
                ui.label(RichText::new("paused").strong());
            }
            if let Some(e) = &u.error {
                ui.colored_label(ui.visuals().error_fg_color, e);
            }
        }
        None => {
            ui.label("waiting for the engine");
        }
    }
}

impl Drop for GuiApp {
    fn drop(&mut self) {
        self.whatif.cancel_and_join();
        self.model.shutdown();
    }
}

/// The key of an egui key press as the key table names it, with Shift (for the arrows); letters
/// are the character typed (Shift+r is `'R'`).
pub fn key_of(event: &egui::Event) -> Option<(Key, bool)> {
    let egui::Event::Key { key, pressed: true, modifiers, .. } = event else { return None };
    let shift = modifiers.shift;
    let k = match key {
        egui::Key::ArrowUp => Key::Up,
        egui::Key::ArrowDown => Key::Down,
        egui::Key::ArrowLeft => Key::Left,
        egui::Key::ArrowRight => Key::Right,
        egui::Key::PageUp => Key::PageUp,
        egui::Key::PageDown => Key::PageDown,
        egui::Key::Tab => Key::Tab,
        egui::Key::Escape => Key::Esc,
        egui::Key::Space => Key::Char(' '),
        egui::Key::Plus => Key::Char('+'),
        egui::Key::Minus => Key::Char('-'),
        egui::Key::Questionmark => Key::Char('?'),
        egui::Key::OpenBracket if shift => Key::Char('{'),
        egui::Key::CloseBracket if shift => Key::Char('}'),
        egui::Key::OpenBracket => Key::Char('['),
        egui::Key::CloseBracket => Key::Char(']'),
        egui::Key::OpenCurlyBracket => Key::Char('{'),
        egui::Key::CloseCurlyBracket => Key::Char('}'),
        egui::Key::Comma => Key::Char(','),
        egui::Key::Period => Key::Char('.'),
        egui::Key::Semicolon if shift => Key::Char(':'),
        egui::Key::Semicolon => Key::Char(';'),
        egui::Key::Colon => Key::Char(':'),
        egui::Key::Quote if shift => Key::Char('"'),
        egui::Key::Quote => Key::Char('\''),
        egui::Key::F1 => Key::F(1),
        egui::Key::F5 => Key::F(5),
        other => {
            let name = other.name();
            let mut chars = name.chars();
            match (chars.next(), chars.next()) {
                (Some(c), None) if c.is_ascii_alphabetic() => {
                    Key::Char(if shift { c.to_ascii_uppercase() } else { c.to_ascii_lowercase() })
                }
                (Some(c), None) if c.is_ascii_digit() => Key::Char(c),
                _ => return None,
            }
        }
    };
    Some((k, shift))
}
