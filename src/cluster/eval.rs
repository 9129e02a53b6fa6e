//! `run` under MPI: rank 0's [`Distributed`] problem sends each batch to every rank and
//! gathers the results; the other ranks [`serve`] until rank 0 says stop.
//!
//! One batch is one broadcast of a command (what to do, how many points, their
//! dimension, an argument), one broadcast of the points, one gather of the byte counts
//! and one variable-count gather of the results: four collectives, whatever P.

use std::sync::atomic::{AtomicU64, Ordering};

use mpi::datatype::PartitionMut;
use mpi::topology::SimpleCommunicator;
use mpi::traits::{Communicator, Root};
use mpi::Count;
use rayon::prelude::*;
use tmdopt_algorithms::{
    Bounds, EvalError, MultiObjective, MultiValue, Objective, Parts, Problem, Report,
    SingleObjective, Varying,
};

use super::wire::{self, Items};

const STOP: u64 = 0;
const COSTS: u64 = 1;
const MULTI: u64 = 2;
const PARTS: u64 = 3;
const ITERATION: u64 = 4;

/// Items `lo..hi` of `n` that rank `rank` of `size` evaluates: contiguous blocks whose
/// sizes differ by at most one.
fn block(n: usize, rank: usize, size: usize) -> std::ops::Range<usize> {
    n * rank / size..n * (rank + 1) / size
}

/// Items `range` of a command, evaluated here: designs' costs through the problem's
/// own batch evaluation (so exactly as in one process), their objectives and
/// constraints likewise, or designs on parts (item `u` is design `u mod n` on part
/// `u / n`) in parallel.
fn local(problem: &dyn Problem, cmd: u64, xs: &[Vec<f64>], range: std::ops::Range<usize>) -> Items {
    match cmd {
        COSTS => {
            let mut out = vec![Ok(0.0); range.len()];
            problem.evaluate_batch(&xs[range], &mut out);
            out.into_iter().map(|r| r.map(|c| vec![c])).collect()
        }
        MULTI => {
            let mut out = vec![Ok(MultiValue::new(Vec::new())); range.len()];
            problem.evaluate_multi_batch(&xs[range], &mut out);
            out.into_iter()
                .map(|r| {
                    r.map(|m| {
                        let mut v = m.objectives;
                        v.extend(m.constraints);
                        v
                    })
                })
                .collect()
        }
        _ => {
            // Items are part-major (item u is design u mod n on part u div n), so the
            // block is a run of designs on each of a few parts: each run is one
            // `evaluate_part_batch`.
            let n = xs.len();
            let runs: Vec<(usize, std::ops::Range<usize>)> = (range.start / n
                ..range.end.div_ceil(n))
                .map(|part| {
                    let lo = range.start.max(part * n);
                    let hi = range.end.min((part + 1) * n);
                    (part, lo - part * n..hi - part * n)
                })
                .collect();
            let per_run: Vec<Items> = runs
                .into_par_iter()
                .map(|(part, designs)| {
                    let mut out = vec![Ok(Vec::new()); designs.len()];
                    problem.evaluate_part_batch(&xs[designs], part, &mut out);
                    out
                })
                .collect();
            per_run.into_iter().flatten().collect()
        }
    }
}

/// This rank's share of a command, evaluated with its rayon threads, then gathered on
/// rank 0 in rank (so item) order. Returns every item on rank 0, nothing elsewhere.
fn share(
    world: &SimpleCommunicator,
    problem: &dyn Problem,
    cmd: u64,
    xs: &[Vec<f64>],
    items: usize,
) -> Result<Option<(Items, usize)>, String> {
    let (rank, size) = (world.rank() as usize, world.size() as usize);
    let mine = local(problem, cmd, xs, block(items, rank, size));
    let mut bytes = Vec::new();
    for r in &mine {
        wire::put(&mut bytes, r);
    }
    let root = world.process_at_rank(0);
    let len = bytes.len() as Count;
    if rank != 0 {
        root.gather_into(&len);
        root.gather_varcount_into(&bytes[..]);
        return Ok(None);
    }
    let mut counts: Vec<Count> = vec![0; size];
    root.gather_into_root(&len, &mut counts[..]);
    let displs: Vec<Count> = counts
        .iter()
        .scan(0, |at, c| {
            let d = *at;
            *at += c;
            Some(d)
        })
        .collect();
    let total: usize = counts.iter().map(|c| *c as usize).sum();
    let mut all = vec![0u8; total];
    {
        let mut part = PartitionMut::new(&mut all[..], &counts[..], &displs[..]);
        root.gather_varcount_into_root(&bytes[..], &mut part);
    }
    let out = wire::take_all(&all)?;
    if out.len() != items {
        return Err(format!(
            "mpi: gathered {} results for {items} items",
            out.len()
        ));
    }
    Ok(Some((out, total)))
}

/// Broadcasts a command from rank 0 (the values are rank 0's; other ranks pass zeros).
fn command(world: &SimpleCommunicator, header: &mut [u64; 4]) {
    world.process_at_rank(0).broadcast_into(&mut header[..]);
}

/// Rank 0: broadcasts the points of a command.
fn send_points(world: &SimpleCommunicator, xs: &[Vec<f64>]) {
    let mut flat: Vec<f64> = xs.iter().flatten().copied().collect();
    world.process_at_rank(0).broadcast_into(&mut flat[..]);
}

/// Another rank: receives the `n` points of dimension `dim` of a command.
fn receive_points(world: &SimpleCommunicator, n: usize, dim: usize) -> Vec<Vec<f64>> {
    let mut flat = vec![0.0; n * dim];
    world.process_at_rank(0).broadcast_into(&mut flat[..]);
    if dim == 0 {
        return vec![Vec::new(); n];
    }
    flat.chunks(dim).map(<[f64]>::to_vec).collect()
}

/// How many items a command of `n` points has: one per point, or per point and part.
fn items(cmd: u64, n: usize, arg: u64) -> usize {
    if cmd == PARTS {
        n * arg as usize
    } else {
        n
    }
}

/// A worker rank's loop: evaluate what rank 0 sends until it says stop.
pub(crate) fn serve(problem: &dyn Problem) -> anyhow::Result<i32> {
    let world = SimpleCommunicator::world();
    loop {
        let mut header = [0u64; 4];
        command(&world, &mut header);
        let [cmd, n, dim, arg] = header;
        match cmd {
            STOP => return Ok(0),
            ITERATION => {
                // Rank 0 makes the same call on the same problem: an error shows there.
                let _ = problem.start_iteration(arg);
            }
            COSTS | MULTI | PARTS => {
                let xs = receive_points(&world, n as usize, dim as usize);
                share(&world, problem, cmd, &xs, items(cmd, xs.len(), arg))
                    .map_err(anyhow::Error::msg)?;
            }
            c => anyhow::bail!("mpi: unknown command {c} from rank 0"),
        }
    }
}

/// Rank 0's view of the problem: every method is the inner problem's, but batches are
/// evaluated by every rank. Stops the workers when dropped.
pub(crate) struct Distributed<'a> {
    inner: &'a dyn Problem,
    size: usize,
    main: std::thread::ThreadId,
    batches: AtomicU64,
    bytes_out: AtomicU64,
    bytes_in: AtomicU64,
}

impl<'a> Distributed<'a> {
    /// Rank 0 of `size` ranks, evaluating `inner`.
    pub(crate) fn new(inner: &'a dyn Problem, size: usize) -> Self {
        Self {
            inner,
            size,
            main: std::thread::current().id(),
            batches: AtomicU64::new(0),
            bytes_out: AtomicU64::new(0),
            bytes_in: AtomicU64::new(0),
        }
    }

    /// MPI is called from the thread that started it only; a batch from another thread
    /// (none in `run`) is evaluated here, with the same result.
    fn world(&self) -> Option<SimpleCommunicator> {
        (std::thread::current().id() == self.main).then(SimpleCommunicator::world)
    }

    /// Sends a batch command and its points; returns every item's result.
    fn spread(
        &self,
        world: &SimpleCommunicator,
        cmd: u64,
        xs: &[Vec<f64>],
        arg: u64,
    ) -> Result<Items, EvalError> {
        let dim = xs.first().map_or(0, Vec::len);
        let mut header = [cmd, xs.len() as u64, dim as u64, arg];
        command(world, &mut header);
        send_points(world, xs);
        let r =
            share(world, self.inner, cmd, xs, items(cmd, xs.len(), arg)).map_err(EvalError::new)?;
        let (results, gathered) = r.unwrap_or_default();
        self.batches.fetch_add(1, Ordering::Relaxed);
        self.bytes_out
            .fetch_add((32 + 8 * xs.len() * dim) as u64, Ordering::Relaxed);
        self.bytes_in.fetch_add(gathered as u64, Ordering::Relaxed);
        Ok(results)
    }

    /// So far: batches (rounds of 4 collectives), bytes broadcast (to every rank) and
    /// bytes gathered (from all ranks together, rank 0's own share included).
    pub(crate) fn traffic(&self) -> (u64, u64, u64) {
        (
            self.batches.load(Ordering::Relaxed),
            self.bytes_out.load(Ordering::Relaxed),
            self.bytes_in.load(Ordering::Relaxed),
        )
    }

    /// Ranks in the job.
    pub(crate) fn size(&self) -> usize {
        self.size
    }

    /// Objectives and constraints of `xs` across the ranks (several, or a cost's).
    fn spread_multi(&self, xs: &[Vec<f64>], out: &mut [Result<MultiValue, EvalError>]) {
        let Some(world) = self.world().filter(|_| !xs.is_empty()) else {
            return self.inner.evaluate_multi_batch(xs, out);
        };
        let m = self.inner.objectives();
        match self.spread(&world, MULTI, xs, 0) {
            Ok(results) => {
                for (o, r) in out.iter_mut().zip(results) {
                    *o = r.map(|mut v| {
                        let constraints = v.split_off(m.min(v.len()));
                        MultiValue {
                            objectives: v,
                            constraints,
                        }
                    });
                }
            }
            Err(e) => out.iter_mut().for_each(|o| *o = Err(e.clone())),
        }
    }
}

impl Drop for Distributed<'_> {
    fn drop(&mut self) {
        if let Some(world) = self.world() {
            command(&world, &mut [STOP, 0, 0, 0]);
        }
    }
}

impl Problem for Distributed<'_> {
    fn name(&self) -> String {
        self.inner.name()
    }
    fn bounds(&self) -> &[Bounds] {
        self.inner.bounds()
    }
    /// The inner problem's kind of objective, evaluated here (spread over the ranks).
    fn objective(&self) -> Objective<'_> {
        match self.inner.objective() {
            Objective::Single(_) => Objective::Single(self),
            Objective::Multi(_) => Objective::Multi(self),
        }
    }
    fn known_optimum(&self) -> Option<f64> {
        self.inner.known_optimum()
    }
    fn best_known(&self) -> Option<f64> {
        self.inner.best_known()
    }
    fn variable_names(&self) -> Vec<String> {
        self.inner.variable_names()
    }
    fn variable_units(&self) -> Vec<&'static str> {
        self.inner.variable_units()
    }
    fn variable_types(&self) -> Vec<tmdopt_algorithms::VariableType> {
        self.inner.variable_types()
    }
    fn warnings(&self) -> Vec<String> {
        self.inner.warnings()
    }
    fn initial_points(&self) -> Vec<Vec<f64>> {
        self.inner.initial_points()
    }
    fn as_parts(&self) -> Option<&dyn Parts> {
        self.inner.as_parts()
    }
    fn as_report(&self) -> Option<&dyn Report> {
        self.inner.as_report()
    }
    /// A varying objective changes on every rank: [`tmdopt_algorithms::Varying::start_iteration`] here
    /// tells the workers.
    fn as_varying(&self) -> Option<&dyn Varying> {
        self.inner.as_varying().map(|_| self as &dyn Varying)
    }
}

impl SingleObjective for Distributed<'_> {
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        self.inner.evaluate(x)
    }
    fn constraints(&self) -> usize {
        self.inner.constraints()
    }
    fn constraint_names(&self) -> Vec<String> {
        self.inner.constraint_names()
    }
    fn evaluate_constrained(&self, x: &[f64]) -> Result<MultiValue, EvalError> {
        self.inner.evaluate_multi(x)
    }
    fn evaluate_constrained_batch(
        &self,
        xs: &[Vec<f64>],
        out: &mut [Result<MultiValue, EvalError>],
    ) {
        self.spread_multi(xs, out);
    }
    fn evaluate_batch(&self, xs: &[Vec<f64>], out: &mut [Result<f64, EvalError>]) {
        let Some(world) = self.world().filter(|_| !xs.is_empty()) else {
            return self.inner.evaluate_batch(xs, out);
        };
        let parts = self.inner.parts();
        let (cmd, arg) = if parts > 1 {
            (PARTS, parts as u64)
        } else {
            (COSTS, 0)
        };
        let results = match self.spread(&world, cmd, xs, arg) {
            Ok(r) => r,
            Err(e) => {
                out.iter_mut().for_each(|o| *o = Err(e.clone()));
                return;
            }
        };
        if parts <= 1 {
            for (o, r) in out.iter_mut().zip(results) {
                *o = r.map(|v| v[0]);
            }
            return;
        }
        // Item u is design u mod n on part u / n: design i's parts are i, i + n, ...
        let n = xs.len();
        for (i, o) in out.iter_mut().enumerate() {
            let mut raw = Vec::with_capacity(parts);
            *o = (|| {
                for p in 0..parts {
                    raw.push(results[p * n + i].clone()?);
                }
                self.inner.combine_parts(&xs[i], &raw)
            })();
        }
    }
}

impl MultiObjective for Distributed<'_> {
    fn objectives(&self) -> usize {
        self.inner.objectives()
    }
    fn objective_names(&self) -> Vec<String> {
        self.inner.objective_names()
    }
    fn constraints(&self) -> usize {
        self.inner.constraints()
    }
    fn evaluate_multi(&self, x: &[f64]) -> Result<MultiValue, EvalError> {
        self.inner.evaluate_multi(x)
    }
    fn evaluate_multi_batch(&self, xs: &[Vec<f64>], out: &mut [Result<MultiValue, EvalError>]) {
        self.spread_multi(xs, out);
    }
    fn reference_point(&self) -> Option<Vec<f64>> {
        self.inner.reference_point()
    }
    fn known_front(&self, n: usize) -> Option<Vec<Vec<f64>>> {
        self.inner.known_front(n)
    }
}

impl Varying for Distributed<'_> {
    fn start_iteration(&self, iteration: u64) -> Result<(), EvalError> {
        if let Some(world) = self.world() {
            command(&world, &mut [ITERATION, 0, 0, iteration]);
        }
        self.inner.start_iteration(iteration)
    }
}
