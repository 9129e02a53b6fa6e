//! A progress bar (indicatif) on standard error; invisible when it is not a terminal.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use tmdopt_algorithms::{IterationInfo, Observer};

/// A bar counting `total` things (`unit`: "runs", "crossings") on standard error, hidden
/// when standard error is no terminal: the one style of every counting bar.
pub fn count_bar(label: &str, total: u64, unit: &str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template(&format!(
            "{{prefix}} [{{elapsed_precise}}] {{wide_bar}} {{pos}}/{{len}} {unit} ({{eta}} left)"
        ))
        .expect("valid template"),
    );
    bar.set_prefix(label.to_string());
    bar
}

/// Progress of one run, by iterations when their number is known, else by evaluations.
pub struct ProgressObserver {
    bar: ProgressBar,
}

impl ProgressObserver {
    /// A bar labelled `label`, hidden when `enabled` is false or stderr is no terminal.
    pub fn new(label: &str, enabled: bool) -> Self {
        let bar = ProgressBar::with_draw_target(
            None,
            if enabled {
                ProgressDrawTarget::stderr()
            } else {
                ProgressDrawTarget::hidden()
            },
        );
        bar.set_style(
            ProgressStyle::with_template(
                "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} {msg}",
            )
            .expect("valid template"),
        );
        bar.set_prefix(label.to_string());
        Self { bar }
    }
}

impl Observer for ProgressObserver {
    fn observe(&mut self, info: &IterationInfo) {
        match (info.max_iterations, info.max_evaluations) {
            (Some(n), _) => {
                self.bar.set_length(n);
                self.bar.set_position(info.iteration);
            }
            (None, Some(n)) => {
                self.bar.set_length(n);
                self.bar.set_position(info.evaluations);
            }
            (None, None) => self.bar.set_position(info.iteration),
        }
        self.bar.set_message(format!("best {:.6e}", info.best_cost));
    }

    fn finish(&mut self, _info: &IterationInfo) {
        self.bar.finish_and_clear();
    }
}
