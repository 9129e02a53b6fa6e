//! `bench` under MPI: rank 0 is the queue. Every other rank asks for a cell, runs it
//! (its evaluations on its rayon threads) and sends the record back with its next
//! request; rank 0 appends each record to `runs.jsonl` as it arrives and answers with
//! the next cell, or with "stop" when none is left (or a cell failed). Rank 0 runs cells
//! from the same queue on a second thread meanwhile, so P ranks are P workers. The cells
//! are the unsharded bench's, with its seeds, so the records are the same whichever rank
//! ran them; only their order in `runs.jsonl` differs, and every summary sorts them.

use std::path::Path;
use std::sync::Mutex;

use mpi::topology::SimpleCommunicator;
use mpi::traits::{Communicator, Destination, Source};

use super::config::BenchPlan;
use super::runner::{run_cell, Sink};
use crate::progress::{Counter, Progress};

const READY: u8 = 0;
const RECORD: u8 = 1;
const FAILED: u8 = 2;
const NONE: u64 = u64::MAX;

/// What rank 0's two hands share: the cells and the next one to give out, and where
/// the records go.
struct Queue<'a> {
    jobs: &'a [(usize, usize, usize)],
    next: Mutex<usize>,
    sink: Sink<'a>,
}

impl Queue<'_> {
    /// The next cell to run, none once all are out or a cell failed.
    fn take(&self) -> Option<(usize, usize, usize)> {
        if self.sink.failed() {
            return None;
        }
        let mut next = self.next.lock().expect("no panics hold it");
        let cell = self.jobs.get(*next).copied()?;
        *next += 1;
        Some(cell)
    }
}

/// Rank 0: hands `jobs` out to the other ranks from its main thread (the only one that
/// calls MPI) and runs cells itself on a second thread, from the same queue; every
/// record is appended to `jsonl` as it arrives. `already` of `total` runs are done (for
/// the progress bar).
pub(crate) fn hand_out(
    plan: &BenchPlan,
    jobs: &[(usize, usize, usize)],
    already: usize,
    total: usize,
    jsonl: &Path,
    progress: Progress,
) -> anyhow::Result<()> {
    let world = SimpleCommunicator::world();
    let bar = Counter::new(progress, "bench", total as u64, "runs", already as u64);
    let queue = Queue {
        jobs,
        next: Mutex::new(0),
        sink: Sink::open(jsonl)?,
    };
    let mut remote = 0;
    let local = std::thread::scope(|scope| {
        let local = scope.spawn(|| {
            let mut ran = 0;
            while let Some(cell) = queue.take() {
                ran += 1;
                match run_cell(plan, cell) {
                    Ok(rec) => {
                        queue
                            .sink
                            .append(&serde_json::to_vec(&rec).expect("records serialise"));
                        bar.inc();
                    }
                    Err(e) => queue.sink.fail(e),
                }
            }
            ran
        });
        let mut working = world.size() - 1;
        while working > 0 {
            let (msg, status) = world.any_process().receive_vec::<u8>();
            let from = world.process_at_rank(status.source_rank());
            match msg.first() {
                Some(&RECORD) => {
                    queue.sink.append(&msg[1..]);
                    bar.inc();
                    remote += 1;
                }
                Some(&FAILED) => queue
                    .sink
                    .fail(String::from_utf8_lossy(&msg[1..]).into_owned()),
                _ => {}
            }
            let cell = match queue.take() {
                Some((pi, oi, run)) => [pi as u64, oi as u64, run as u64],
                None => {
                    working -= 1;
                    [NONE; 3]
                }
            };
            from.send(&cell[..]);
        }
        local
            .join()
            .unwrap_or_else(|p| std::panic::resume_unwind(p))
    });
    bar.finish();
    errln!(
        "mpi: {} ranks; rank 0 ran {local} cells, the others {remote}",
        world.size()
    );
    queue.sink.finish()
}

/// Any other rank: asks rank 0 for cells and runs them until told to stop.
pub(crate) fn work(plan: &BenchPlan) -> anyhow::Result<i32> {
    let world = SimpleCommunicator::world();
    let root = world.process_at_rank(0);
    let mut reply = vec![READY];
    loop {
        root.send(&reply[..]);
        let (cell, _) = root.receive_vec::<u64>();
        if cell.first().map_or(true, |&c| c == NONE) {
            return Ok(0);
        }
        let cell = (cell[0] as usize, cell[1] as usize, cell[2] as usize);
        reply = match run_cell(plan, cell) {
            Ok(rec) => {
                let mut m = vec![RECORD];
                m.extend(serde_json::to_vec(&rec)?);
                m
            }
            Err(e) => {
                let mut m = vec![FAILED];
                m.extend(e.into_bytes());
                m
            }
        };
    }
}
