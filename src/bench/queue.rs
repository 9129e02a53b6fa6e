//! `bench` under MPI: rank 0 is the queue. Every other rank asks for a cell, runs it
//! (its evaluations on its rayon threads) and sends the record back with its next
//! request; rank 0 appends each record to `runs.jsonl` as it arrives and answers with
//! the next cell, or with "stop" when none is left (or a cell failed). The cells are the
//! unsharded bench's, with its seeds, so the records are the same whichever rank ran
//! them; only their order in `runs.jsonl` differs, and every summary sorts them.

use std::io::Write as _;
use std::path::Path;

use mpi::topology::SimpleCommunicator;
use mpi::traits::{Communicator, Destination, Source};

use super::config::BenchPlan;
use super::runner::run_cell;
use crate::output::path_error;
use crate::progress::{Counter, Progress};

const READY: u8 = 0;
const RECORD: u8 = 1;
const FAILED: u8 = 2;
const NONE: u64 = u64::MAX;

/// Rank 0: hands `jobs` out to the other ranks and appends their records to `jsonl`.
/// `already` of `total` runs are done (for the progress bar).
pub(crate) fn hand_out(
    jobs: &[(usize, usize, usize)],
    already: usize,
    total: usize,
    jsonl: &Path,
    progress: Progress,
) -> anyhow::Result<()> {
    let world = SimpleCommunicator::world();
    let bar = Counter::new(progress, "bench", total as u64, "runs", already as u64);
    let mut sink = std::fs::OpenOptions::new()
        .append(true)
        .open(jsonl)
        .map_err(|e| path_error("cannot write", jsonl, &e))?;
    let mut next = 0;
    let mut working = world.size() - 1;
    let mut failure: Option<String> = None;
    while working > 0 {
        let (msg, status) = world.any_process().receive_vec::<u8>();
        let from = world.process_at_rank(status.source_rank());
        match msg.first() {
            Some(&RECORD) => {
                let mut line = msg[1..].to_vec();
                line.push(b'\n');
                if let Err(e) = sink.write_all(&line).and_then(|_| sink.flush()) {
                    failure.get_or_insert(path_error("cannot write", jsonl, &e).to_string());
                }
                bar.inc();
            }
            Some(&FAILED) => {
                failure.get_or_insert(String::from_utf8_lossy(&msg[1..]).into_owned());
            }
            _ => {}
        }
        let cell = match jobs.get(next).filter(|_| failure.is_none()) {
            Some(&(pi, oi, run)) => {
                next += 1;
                [pi as u64, oi as u64, run as u64]
            }
            None => {
                working -= 1;
                [NONE; 3]
            }
        };
        from.send(&cell[..]);
    }
    bar.finish();
    if let Some(e) = failure {
        anyhow::bail!(e);
    }
    Ok(())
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
