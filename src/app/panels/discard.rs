//! The question asked before something would throw the live run away (a lesson started, an
//! environment or a run's file opened while a run is evolving, or in the page, where a run
//! lives only in memory, once it has any generation): go on, or keep the run.

use egui::Context;

use crate::app::action::Action;

/// What the studio is asking: the run that would be lost and what would replace it.
#[derive(Clone, Debug)]
pub struct DiscardQuestion {
    /// The question's text, e.g. "Starting the lesson ends the run in the page (generation
    /// 37 of 512); its files are lost unless downloaded first."
    pub text: String,
    /// The go-ahead button's label, e.g. "Start the lesson".
    pub go: String,
    /// What is done if the user goes on.
    pub then: Box<Action>,
}

/// Draws the question as a modal window while there is one; pushes
/// [`Action::AnswerDiscard`] with the answer.
pub fn ui(ctx: &Context, q: Option<&DiscardQuestion>, out: &mut Vec<Action>) {
    let Some(q) = q else {
        return;
    };
    egui::Modal::new(egui::Id::unique("hexevo-discard-question")).show(ctx, |ui| {
        ui.set_max_width(420.0);
        ui.heading("Leave the run?");
        ui.label(&q.text);
        ui.add_space(6.0);
        ui.horizontal(|ui| {
            if ui
                .button("Keep the run")
                .on_hover_text("do nothing: the run goes on as it was")
                .clicked()
            {
                out.push(Action::AnswerDiscard(false));
            }
            if ui
                .button(&q.go)
                .on_hover_text("go on: the run is left behind")
                .clicked()
            {
                out.push(Action::AnswerDiscard(true));
            }
        });
    });
}
