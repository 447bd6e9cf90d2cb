//! The studio's frame: poll the background work, lay out the panels (each handed the
//! narrow view it draws and its own state), then apply the actions they pushed.

use super::*;

impl Studio {
    /// Draws one frame of the studio. `gpu` is the eframe wgpu render state (None in
    /// headless UI tests: the colony is then drawn with egui's painter). The panels push
    /// [`Action`]s; they are applied after the layout.
    pub fn ui(&mut self, ui: &mut Ui, gpu: Option<&egui_wgpu::RenderState>) {
        let ctx = ui.ctx().clone();
        self.poll_work(&ctx, gpu);
        ctx.set_theme(if self.dark {
            egui::Theme::Dark
        } else {
            egui::Theme::Light
        });
        self.apply_font_scale(&ctx);
        // Shortcuts first: a key they take is not also a focused button's.
        let mut actions =
            crate::app::shortcuts::read(&ctx, self.lessons.presenter, self.lessons.shortcuts_open);
        let out = &mut actions;
        let presenter = self.lessons.presenter;

        // Side and bottom panels take at most a share of the window, so the colony view and
        // its replay controls keep room at any window size and UI zoom (Ctrl +).
        let full = ctx.content_rect().size();
        let top = panels::top_bar::TopBar {
            run: self.run(),
            lessons: &self.lessons,
            catalogue: &self.catalogue,
            dark: self.dark,
            extend_field: self.browser.extend_field,
            browse_text: self.browse_bar_text(),
        };
        egui::Panel::top("hexevo-top").show(ui, |ui| panels::top_bar::ui(ui, &top, out));
        if !presenter {
            self.side_panels_ui(ui, gpu, out);
        }
        if let (Some(lesson), true) = (&self.lessons.open, presenter) {
            egui::Panel::right("hexevo-lesson")
                .resizable(true)
                .default_size(380.0_f32.min(full.x * 0.3))
                .max_size((full.x * 0.45).max(160.0))
                .show(ui, |ui| {
                    egui::ScrollArea::vertical()
                        .auto_shrink([false, false])
                        .show(ui, |ui| panels::lesson::ui(ui, lesson, presenter, out))
                });
        }
        if !presenter {
            let run = self.run();
            let shown_gen = self.shown.as_ref().and_then(|s| s.generation);
            let (fitness, successes) = egui::Panel::bottom("hexevo-plot")
                .resizable(true)
                .default_size(200.0_f32.min(full.y * 0.2))
                .max_size((full.y * 0.33).max(80.0))
                .show(ui, |ui| panels::fitness_plot::ui(ui, &run, shown_gen, out))
                .inner;
            self.plot_bounds = Some(fitness);
            self.success_plot_bounds = Some(successes);
        }
        egui::CentralPanel::default().show(ui, |ui| self.central_ui(ui, gpu, out));
        self.windows_ui(&ctx, out);
        for a in actions {
            self.apply(a, gpu);
        }
        self.sync_lab(&ctx);
        self.automation_step(&ctx);
    }

    /// Takes in what the background work did since the last frame (the worker's events,
    /// the lab's result, the workbench's and the History window's jobs) and asks for the
    /// next frame as the work needs it.
    fn poll_work(&mut self, ctx: &egui::Context, gpu: Option<&egui_wgpu::RenderState>) {
        self.drain_events();
        self.poll_lab();
        self.repaint = Some(ctx.clone());
        for m in self.bench.poll() {
            self.message = Some(m);
        }
        if let Some(m) = self.history.poll() {
            self.message = Some(m);
        }
        if let Some(line) = self.history.job.as_ref().map(|j| j.progress()) {
            if !line.is_empty() {
                self.message = Some(line);
            }
        }
        if let Some(k) = self.history.advance() {
            self.show_ancestor(k);
        }
        if self.history.playing.is_some() {
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
        if let Some(line) = self.bench.progress() {
            self.message = Some(line);
        }
        if let (None, Some(g)) = (self.cpu_drawn, gpu) {
            // Asked once: the adapter does not change.
            self.cpu_drawn = Some(g.adapter.get_info().device_type == wgpu::DeviceType::Cpu);
        }
        let throttled = self.frames_throttled();
        self.throttled
            .store(throttled, std::sync::atomic::Ordering::Relaxed);
        let dt = self.frames.tick();
        let playing = self.replay.advance(self.shown.as_ref(), dt);
        let busy = self.bench.busy() || self.history.busy();
        if busy && JOBS_RUN_IN_FRAMES {
            // The page's jobs run in the frames' polls: a frame follows a frame until done.
            ctx.request_repaint();
        } else if throttled {
            ctx.request_repaint_after(THROTTLED_FRAME);
        } else if busy {
            // A job's end wakes the studio; this keeps its progress text fresh.
            ctx.request_repaint_after(Duration::from_millis(100));
        } else if playing {
            ctx.request_repaint_after(Duration::from_millis(16));
        }
    }

    /// The windows over the panels: the shortcuts, Compare, the generation view, History
    /// and the question before a run is left behind.
    fn windows_ui(&mut self, ctx: &egui::Context, out: &mut Vec<Action>) {
        panels::shortcuts::ui(ctx, self.lessons.shortcuts_open, out);
        let page = self.files.mode() == FileMode::Downloads;
        panels::compare::window(ctx, &mut self.bench, self.shown.is_some(), page, out);
        let g = self.shown.as_ref().and_then(|s| s.generation);
        panels::generation::window(ctx, &mut self.bench, g, out);
        let can_load = self.can_load_history();
        panels::history::window(ctx, &mut self.history, g, can_load, self.dark, page, out);
        panels::discard::ui(ctx, self.discard.as_ref(), out);
    }

    /// Sets egui's text sizes for the mode (presenter mode's large text), when it changes.
    fn apply_font_scale(&mut self, ctx: &egui::Context) {
        let scale = self.lessons.font_scale();
        if self.lessons.applied_font_scale == Some(scale) {
            return;
        }
        let sizes = egui::style::default_text_styles();
        ctx.all_styles_mut(|st| {
            for (k, f) in &sizes {
                st.text_styles.insert(
                    k.clone(),
                    egui::FontId::new(f.size * scale, f.family.clone()),
                );
            }
        });
        self.lessons.applied_font_scale = Some(scale);
    }

    /// The status bar and the side panels (hidden in presenter mode).
    fn side_panels_ui(
        &mut self,
        ui: &mut Ui,
        gpu: Option<&egui_wgpu::RenderState>,
        out: &mut Vec<Action>,
    ) {
        let page = self.files.mode() == FileMode::Downloads;
        let full = ui.ctx().content_rect().size();
        let (run, message) = (self.run(), self.message.as_deref());
        egui::Panel::bottom("hexevo-status")
            .show(ui, |ui| panels::status_bar::ui(ui, &run, page, message));
        egui::Panel::left("hexevo-left")
            .resizable(true)
            .default_size(290.0_f32.min(full.x * 0.23))
            .max_size((full.x * 0.27).max(120.0))
            .show(ui, |ui| {
                // Wide content is clipped at the panel's share, not allowed to widen it.
                egui::ScrollArea::vertical()
                    .auto_shrink([false, false])
                    .show(ui, |ui| self.left_panel_ui(ui, gpu, out));
            });
        // On a screen taller than wide (a tablet in portrait) the design lab, legend and
        // genome inspector go below the view, so the colony view keeps the width.
        let portrait = full.y > full.x * 1.1;
        let right = if portrait {
            egui::Panel::bottom("hexevo-right-below")
                .default_size(340.0_f32.min(full.y * 0.32))
                .max_size((full.y * 0.45).max(140.0))
        } else {
            egui::Panel::right("hexevo-right")
                .default_size(400.0_f32.min(full.x * 0.31))
                .max_size((full.x * 0.31).max(140.0))
        };
        right.resizable(true).show(ui, |ui| {
            egui::ScrollArea::vertical()
                .auto_shrink([false, false])
                .show(ui, |ui| self.right_panel_ui(ui, out));
        });
    }

    /// The left panel: the lesson, the Experiment panel, the run browser, Export, the world
    /// editor and the workbench, each given its own state and what it reads.
    fn left_panel_ui(
        &mut self,
        ui: &mut Ui,
        gpu: Option<&egui_wgpu::RenderState>,
        out: &mut Vec<Action>,
    ) {
        // The page has no Export panel (its Files window downloads a PNG) and exports no
        // animation (the desktop and the CLI do).
        let page = self.files.mode() == FileMode::Downloads;
        let browsing = self.source == Source::Browse;
        let shown_browsed = if browsing {
            self.browsed.as_ref()
        } else {
            None
        };
        if let Some(lesson) = &self.lessons.open {
            egui::CollapsingHeader::new("Lesson")
                .default_open(true)
                .show(ui, |ui| panels::lesson::ui(ui, lesson, false, out));
        }
        egui::CollapsingHeader::new("Experiment")
            .default_open(true)
            .show(ui, |ui| {
                panels::experiment::ui(
                    ui,
                    &mut self.plan,
                    shown_browsed,
                    self.live.state,
                    self.files.mode(),
                    out,
                )
            });
        egui::CollapsingHeader::new("Run browser")
            .default_open(true)
            .show(ui, |ui| {
                panels::run_browser::ui(
                    ui,
                    &mut self.browser,
                    self.browsed.as_ref(),
                    browsing,
                    page,
                    out,
                )
            });
        if !page {
            egui::CollapsingHeader::new("Export")
                .default_open(true)
                .show(ui, |ui| {
                    panels::export::ui(
                        ui,
                        &mut self.export,
                        self.live.run_dir.as_deref(),
                        gpu.is_some() && self.shown.is_some(),
                        out,
                    )
                });
        }
        egui::CollapsingHeader::new("World editor")
            .default_open(true)
            .show(ui, |ui| {
                panels::editor::ui(ui, &mut self.editor, self.dark, out)
            });
        egui::CollapsingHeader::new("Workbench")
            .default_open(true)
            .show(ui, |ui| {
                let inputs = panels::workbench::WorkbenchInputs {
                    run_dir: self.live.run_dir.as_deref(),
                    shown: self.shown.is_some(),
                    page,
                };
                panels::workbench::ui(ui, &mut self.bench, &mut self.history.open, &inputs, out)
            });
    }

    /// The right panel (below the view in portrait): the design lab, the legend and the
    /// genome inspector.
    fn right_panel_ui(&mut self, ui: &mut Ui, out: &mut Vec<Action>) {
        panels::lab::open_button(ui, self.lab.open, out);
        if self.lab.open {
            let inputs = panels::lab::LabInputs {
                world: &self.world,
                dark: self.dark,
                files: self.files.mode(),
            };
            panels::lab::ui(ui, &mut self.lab, &inputs, out);
            ui.separator();
        }
        egui::CollapsingHeader::new("Colony view legend")
            .default_open(true)
            .show(ui, |ui| panels::legend::ui(ui, self.dark));
        let genome = panels::genome::GenomeInputs {
            shown: self.shown.as_ref(),
            frame: self.current_frame(),
            world: &self.world,
            dark: self.dark,
            selected_slot: self.selected_slot,
        };
        panels::genome::ui(ui, &genome, out);
    }

    /// The central panel: the replay controls above the colony view.
    fn central_ui(
        &mut self,
        ui: &mut Ui,
        gpu: Option<&egui_wgpu::RenderState>,
        out: &mut Vec<Action>,
    ) {
        // The panel's own rectangle, before any row could widen it.
        let area = ui.max_rect();
        let inputs = panels::replay::ReplayInputs {
            shown: self.shown.as_ref(),
            env_name: &self.env.name,
            gaits: &self.world.gaits,
            population: self.live.population.as_deref(),
            population_matches: self.population_matches_shown(),
            show_population: self.show_population,
            evolving: matches!(self.live.state, RunState::Running | RunState::Paused),
            world_edited: self.editor.changed_since_open(),
        };
        panels::replay::ui(ui, &mut self.replay, &inputs, out);
        let fitted = self.fitted_scene();
        let hover = Hover {
            world: &self.world,
            env: &self.env,
            frame: self.replay.frame_of(self.shown.as_ref()),
        };
        let edit = self.editor.active.then_some(&self.editor);
        let (g, robot) = panels::colony_view::ui(
            ui,
            gpu,
            area,
            &mut self.camera,
            fitted,
            &hover,
            self.dark,
            edit,
            out,
        );
        self.view_geometry = Some(g);
        self.robot = robot;
    }

    fn automation_step(&mut self, ctx: &egui::Context) {
        let g = self.view_geometry;
        let inputs = AutomationInputs {
            generations: self.live.summaries.len() as u32,
            at_rest: matches!(self.live.state, RunState::Paused | RunState::Finished),
            failed: matches!(self.live.state, RunState::Stopped) && self.message.is_some(),
            colony_px: g.map(|g| g.colony_px),
            robot: self.robot,
        };
        match self.automation.step(ctx, &inputs) {
            AutomationStep::None => {}
            AutomationStep::HoldReplay => self.replay.hold_at_end(self.shown.as_ref()),
            AutomationStep::Failed(m) => self.message = Some(m),
        }
    }
}
