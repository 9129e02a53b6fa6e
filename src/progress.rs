//! Progress on standard error: an indicatif bar when standard error is a terminal, a
//! plain line every 10 s when it is not (a log file, CI, `nohup`), nothing with `--quiet`.
//!
//! `TMDOPT_PROGRESS_INTERVAL_S` sets the seconds between plain lines (0: after every
//! iteration or run; for tests). Progress never goes to standard output, which carries
//! the results.

use std::io::IsTerminal as _;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use tmdopt_algorithms::{IterationInfo, Observer};

use crate::error::InputError;

/// The environment variable that sets the seconds between plain progress lines.
pub const INTERVAL_ENV: &str = "TMDOPT_PROGRESS_INTERVAL_S";

/// Seconds between plain progress lines unless [`INTERVAL_ENV`] says otherwise.
pub const DEFAULT_INTERVAL_S: f64 = 10.0;

/// The `--quiet` flag of the commands that show progress.
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct ProgressArgs {
    /// Show no progress on standard error (results, warnings and errors still appear).
    /// Without a terminal, progress is a plain line every 10 s (TMDOPT_PROGRESS_INTERVAL_S
    /// sets the seconds).
    #[arg(long, short)]
    pub quiet: bool,
}

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Progress {
    /// An indicatif bar (standard error is a terminal).
    Bar,
    /// A plain line at most every `every` (standard error is no terminal).
    Lines {
        /// Time between two lines.
        every: Duration,
    },
    /// Nothing (`--quiet`).
    Quiet,
}

impl Progress {
    /// The progress of this process: from `--quiet`, whether standard error is a
    /// terminal and [`INTERVAL_ENV`].
    pub fn of(args: ProgressArgs) -> Result<Self, InputError> {
        let env = std::env::var(INTERVAL_ENV).ok();
        Self::choose(args.quiet, std::io::stderr().is_terminal(), env.as_deref())
    }

    /// The choice itself: `quiet` wins, then a terminal gets the bar, else plain lines
    /// every `interval_s` seconds (default [`DEFAULT_INTERVAL_S`]); a bad interval is an
    /// error naming the variable.
    pub fn choose(
        quiet: bool,
        terminal: bool,
        interval_s: Option<&str>,
    ) -> Result<Self, InputError> {
        let every = match interval_s.map(str::trim) {
            None | Some("") => DEFAULT_INTERVAL_S,
            Some(s) => match s.parse::<f64>() {
                Ok(v) if v.is_finite() && v >= 0.0 => v,
                _ => {
                    return Err(InputError::new(format!(
                        "{INTERVAL_ENV}: expected a number of seconds >= 0, got \"{s}\""
                    )))
                }
            },
        };
        Ok(if quiet {
            Progress::Quiet
        } else if terminal {
            Progress::Bar
        } else {
            Progress::Lines {
                every: Duration::from_secs_f64(every),
            }
        })
    }
}

/// A duration for a person: `<1 s`, `42 s`, `3 min 5 s`, `2 h 10 min`.
pub fn duration_text(seconds: f64) -> String {
    if !seconds.is_finite() {
        return "?".into();
    }
    if seconds < 1.0 {
        return "<1 s".into();
    }
    let s = seconds.round() as u64;
    match s {
        0..=59 => format!("{s} s"),
        60..=3599 => format!("{} min {} s", s / 60, s % 60),
        _ => format!("{} h {} min", s / 3600, s % 3600 / 60),
    }
}

/// `, about 3 min 5 s left` when `fraction` (0..1) of the work took `elapsed_s`
/// (`, <1 s left` at the end); nothing before any work is done.
fn left_text(elapsed_s: f64, fraction: f64) -> String {
    if fraction <= 0.0 {
        return String::new();
    }
    let eta = elapsed_s * (1.0 - fraction.min(1.0)) / fraction;
    if eta < 1.0 {
        ", <1 s left".into()
    } else {
        format!(", about {} left", duration_text(eta))
    }
}

fn style(template: &str) -> ProgressStyle {
    ProgressStyle::with_template(template)
        .expect("valid template")
        // indicatif's own {eta} shows "0s" for anything under a second.
        .with_key("eta", |s: &ProgressState, w: &mut dyn std::fmt::Write| {
            let _ = w.write_str(&duration_text(s.eta().as_secs_f64()));
        })
}

/// A plain line at most every `every`.
struct Lines {
    every: Duration,
    last: Instant,
    printed: bool,
}

impl Lines {
    fn new(every: Duration) -> Self {
        Self {
            every,
            last: Instant::now(),
            printed: false,
        }
    }

    /// Prints `line()` if the interval has passed since the last one (or the start).
    fn tick(&mut self, line: impl FnOnce() -> String) {
        if self.last.elapsed() >= self.every {
            errln!("{}", line());
            self.last = Instant::now();
            self.printed = true;
        }
    }
}

/// Counts `total` things (runs of a bench) from several threads.
pub struct Counter {
    label: String,
    unit: String,
    total: u64,
    already: u64,
    start: Instant,
    show: Show,
}

enum Show {
    Bar(ProgressBar),
    Lines(Mutex<(u64, Lines)>),
    Quiet,
}

impl Counter {
    /// A counter of `total` `unit` ("runs") labelled `label`, `already` of them done.
    pub fn new(progress: Progress, label: &str, total: u64, unit: &str, already: u64) -> Self {
        let show = match progress {
            Progress::Bar => {
                let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
                bar.set_style(style(&format!(
                    "{{prefix}} [{{elapsed_precise}}] {{wide_bar}} {{pos}}/{{len}} {unit} ({{eta}} left)"
                )));
                bar.set_prefix(label.to_string());
                bar.set_position(already);
                Show::Bar(bar)
            }
            Progress::Lines { every } => Show::Lines(Mutex::new((already, Lines::new(every)))),
            Progress::Quiet => Show::Quiet,
        };
        Self {
            label: label.into(),
            unit: unit.into(),
            total,
            already,
            start: Instant::now(),
            show,
        }
    }

    fn line(&self, done: u64, finished: bool) -> String {
        let elapsed = self.start.elapsed().as_secs_f64();
        let mut s = format!(
            "{}: {done}/{} {}, {} elapsed",
            self.label,
            self.total,
            self.unit,
            duration_text(elapsed)
        );
        if !finished {
            // The rate of this session only: runs done before a resume took no time here.
            let todo = self.total.saturating_sub(self.already).max(1) as f64;
            let frac = done.saturating_sub(self.already) as f64 / todo;
            s.push_str(&left_text(elapsed, frac));
        }
        s
    }

    /// One more done.
    pub fn inc(&self) {
        match &self.show {
            Show::Bar(bar) => bar.inc(1),
            Show::Lines(m) => {
                let mut g = m.lock().expect("no panics hold it");
                let (done, lines) = &mut *g;
                *done += 1;
                let done = *done;
                lines.tick(|| self.line(done, false));
            }
            Show::Quiet => {}
        }
    }

    /// Ends the count: the bar disappears; plain lines end with a last one if any was
    /// printed.
    pub fn finish(&self) {
        match &self.show {
            Show::Bar(bar) => bar.finish_and_clear(),
            Show::Lines(m) => {
                let g = m.lock().expect("no panics hold it");
                if g.1.printed {
                    errln!("{}", self.line(g.0, true));
                }
            }
            Show::Quiet => {}
        }
    }
}

/// Progress of one run, by iterations when their number is known, else by evaluations.
pub struct ProgressObserver {
    label: String,
    show: RunShow,
}

enum RunShow {
    Bar(ProgressBar),
    Lines(Lines),
    Quiet,
}

impl ProgressObserver {
    /// Progress of the run labelled `label` ("woa on f1").
    pub fn new(label: &str, progress: Progress) -> Self {
        let show = match progress {
            Progress::Bar => {
                let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
                bar.set_style(style(
                    "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} {msg} ({eta} left)",
                ));
                bar.set_prefix(label.to_string());
                RunShow::Bar(bar)
            }
            Progress::Lines { every } => RunShow::Lines(Lines::new(every)),
            Progress::Quiet => RunShow::Quiet,
        };
        Self {
            label: label.into(),
            show,
        }
    }
}

/// `best 4.062e-4`, or for several objectives `front 57 points, hypervolume 0.8612`.
fn best_text(info: &IterationInfo, digits: usize) -> String {
    match info.front {
        Some((n, Some(hv))) => format!("front {n} points, hypervolume {hv:.digits$}"),
        Some((n, None)) => format!("front {n} points"),
        None => format!("best {:.digits$e}", info.best_cost),
    }
}

/// `label: iteration 57/200, 5700 evaluations, best 4.062e-4, 1 min 3 s elapsed, about 2
/// min 40 s left`.
fn run_line(label: &str, info: &IterationInfo, finished: bool) -> String {
    let iterations = match info.max_iterations {
        Some(n) => format!("iteration {}/{n}", info.iteration),
        None => format!("iteration {}", info.iteration),
    };
    let evaluations = match info.max_evaluations {
        Some(n) => format!("{}/{n} evaluations", info.evaluations),
        None => format!("{} evaluations", info.evaluations),
    };
    let mut s = format!(
        "{label}: {}{iterations}, {evaluations}, {}, {} elapsed",
        if finished { "done, " } else { "" },
        best_text(info, 4),
        duration_text(info.elapsed_s)
    );
    // The first limit hit ends the run.
    let frac = [
        info.max_iterations
            .map(|n| info.iteration as f64 / n.max(1) as f64),
        info.max_evaluations
            .map(|n| info.evaluations as f64 / n.max(1) as f64),
    ]
    .into_iter()
    .flatten()
    .fold(None, |m: Option<f64>, f| Some(m.map_or(f, |m| m.max(f))));
    if let (false, Some(f)) = (finished, frac) {
        s.push_str(&left_text(info.elapsed_s, f));
    }
    s
}

impl Observer for ProgressObserver {
    fn observe(&mut self, info: &IterationInfo) {
        match &mut self.show {
            RunShow::Bar(bar) => {
                match (info.max_iterations, info.max_evaluations) {
                    (Some(n), _) => {
                        bar.set_length(n);
                        bar.set_position(info.iteration);
                    }
                    (None, Some(n)) => {
                        bar.set_length(n);
                        bar.set_position(info.evaluations);
                    }
                    (None, None) => bar.set_position(info.iteration),
                }
                bar.set_message(best_text(info, 6));
            }
            RunShow::Lines(lines) => lines.tick(|| run_line(&self.label, info, false)),
            RunShow::Quiet => {}
        }
    }

    fn finish(&mut self, info: &IterationInfo) {
        match &mut self.show {
            RunShow::Bar(bar) => bar.finish_and_clear(),
            RunShow::Lines(lines) if lines.printed => {
                errln!("{}", run_line(&self.label, info, true));
            }
            RunShow::Lines(_) | RunShow::Quiet => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_like_a_person_writes_them() {
        assert_eq!(duration_text(0.0), "<1 s");
        assert_eq!(duration_text(0.4), "<1 s");
        assert_eq!(duration_text(1.0), "1 s");
        assert_eq!(duration_text(59.4), "59 s");
        assert_eq!(duration_text(185.0), "3 min 5 s");
        assert_eq!(duration_text(7800.0), "2 h 10 min");
        assert_eq!(duration_text(f64::NAN), "?");
    }

    #[test]
    fn quiet_wins_then_a_terminal_gets_the_bar() {
        let ten = Duration::from_secs(10);
        assert_eq!(Progress::choose(true, true, None).unwrap(), Progress::Quiet);
        assert_eq!(
            Progress::choose(true, false, None).unwrap(),
            Progress::Quiet
        );
        assert_eq!(Progress::choose(false, true, None).unwrap(), Progress::Bar);
        assert_eq!(
            Progress::choose(false, false, None).unwrap(),
            Progress::Lines { every: ten }
        );
        assert_eq!(
            Progress::choose(false, false, Some("0")).unwrap(),
            Progress::Lines {
                every: Duration::ZERO
            }
        );
        let e = Progress::choose(false, false, Some("-1")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "TMDOPT_PROGRESS_INTERVAL_S: expected a number of seconds >= 0, got \"-1\""
        );
    }

    #[test]
    fn a_run_line_says_where_the_run_is_and_what_is_left() {
        let info = IterationInfo {
            iteration: 50,
            evaluations: 5000,
            best_cost: 4.0625e-4,
            front: None,
            elapsed_s: 60.0,
            max_iterations: Some(200),
            max_evaluations: None,
        };
        assert_eq!(
            run_line("woa on bridge-tmd", &info, false),
            "woa on bridge-tmd: iteration 50/200, 5000 evaluations, best 4.0625e-4, 1 min 0 s elapsed, about 3 min 0 s left"
        );
        assert_eq!(
            run_line("woa on bridge-tmd", &info, true),
            "woa on bridge-tmd: done, iteration 50/200, 5000 evaluations, best 4.0625e-4, 1 min 0 s elapsed"
        );
        let front = Some((57, Some(0.86126)));
        let multi = IterationInfo { front, ..info };
        assert_eq!(
            run_line("nsga2 on zdt1", &multi, true),
            "nsga2 on zdt1: done, iteration 50/200, 5000 evaluations, front 57 points, hypervolume 0.8613, 1 min 0 s elapsed"
        );
    }
}
