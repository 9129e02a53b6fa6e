//! Runs across processes with MPI (cargo feature `mpi`, the rsmpi crate).
//!
//! Under `mpirun -n P`, rank 0 owns the optimiser, the RNG, the evaluation count and
//! every output; the other ranks hold the same problem (built from the same config,
//! deterministically) and only evaluate what rank 0 sends them:
//! - `run`: every population (and for a problem with [`tmdopt_algorithms::Parts::parts`], every
//!   design × part pair: the robust bridge's design × sample member) is split over all
//!   ranks in contiguous blocks, each rank evaluating its block with its rayon threads,
//!   and the results are gathered in index order. Nothing random happens off rank 0 and
//!   each point is evaluated on its own, so the run is bit-identical to the same run in
//!   one process, for any P.
//! - `bench`: rank 0 hands out the cells one at a time to whichever rank asks and writes
//!   every record (`bench::queue`).
//!
//! Only the main thread calls MPI (threading level "funneled"). A process started
//! without an MPI launcher, or a build without the feature, runs alone: [`role`] is
//! [`Role::Alone`]. A rank that dies ends the job through the launcher (mpirun stops
//! every rank); outputs and checkpoints are written atomically by rank 0, so the last
//! checkpoint is intact and `--resume` continues it under any number of ranks.

#[cfg(feature = "mpi")]
mod eval;
#[cfg(feature = "mpi")]
mod wire;

#[cfg(feature = "mpi")]
pub(crate) use eval::{serve, Distributed};

use std::sync::OnceLock;

use tmdopt_algorithms::Problem;

/// What this process is in the job.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
// Without the `mpi` feature every process is alone.
#[cfg_attr(not(feature = "mpi"), allow(dead_code))]
pub(crate) enum Role {
    /// No MPI (or one rank): everything as usual.
    Alone,
    /// Rank 0 of `size` ranks: runs the optimiser and writes the outputs.
    Root {
        /// Ranks in the job.
        size: usize,
    },
    /// Another rank: evaluates for rank 0.
    Worker,
}

static ROLE: OnceLock<Role> = OnceLock::new();

/// This process's role (set by [`start`]; [`Role::Alone`] before).
pub(crate) fn role() -> Role {
    ROLE.get().copied().unwrap_or(Role::Alone)
}

/// Whether this process only evaluates for rank 0 (no outputs, no messages).
pub(crate) fn is_worker() -> bool {
    role() == Role::Worker
}

/// Keeps MPI initialised while it lives (finalised on drop).
pub(crate) struct Session {
    #[cfg(feature = "mpi")]
    _universe: Option<mpi::environment::Universe>,
}

/// Whether an MPI launcher started this process (mpirun, mpiexec, srun with PMI).
#[cfg(feature = "mpi")]
fn launched() -> bool {
    [
        "OMPI_COMM_WORLD_SIZE",
        "PMI_SIZE",
        "PMIX_RANK",
        "PMI_RANK",
        "MPI_LOCALNRANKS",
    ]
    .iter()
    .any(|v| std::env::var_os(v).is_some())
}

/// Starts MPI when an MPI launcher started this process (feature `mpi`); otherwise does
/// nothing. Call once, at the start of the program, and keep the session until the end.
pub(crate) fn start() -> Session {
    #[cfg(feature = "mpi")]
    {
        use mpi::traits::Communicator;
        if launched() {
            if let Some((universe, _)) = mpi::initialize_with_threading(mpi::Threading::Funneled) {
                let world = universe.world();
                let size = world.size() as usize;
                let role = match (world.rank(), size) {
                    (_, 1) => Role::Alone,
                    (0, _) => Role::Root { size },
                    _ => Role::Worker,
                };
                let _ = ROLE.set(role);
                return Session {
                    _universe: Some(universe),
                };
            }
        }
        Session { _universe: None }
    }
    #[cfg(not(feature = "mpi"))]
    Session {}
}

/// The problem `run` hands to the executor: on rank 0 of several, one that spreads its
/// batches over every rank; otherwise `problem` itself.
pub(crate) enum Evaluation<'a> {
    /// In this process.
    Local(&'a dyn Problem),
    /// Over every rank.
    #[cfg(feature = "mpi")]
    Distributed(Distributed<'a>),
}

impl<'a> Evaluation<'a> {
    /// `problem`, distributed when this is rank 0 of several.
    pub(crate) fn of(problem: &'a dyn Problem) -> Self {
        match role() {
            #[cfg(feature = "mpi")]
            Role::Root { size } => Self::Distributed(Distributed::new(problem, size)),
            _ => Self::Local(problem),
        }
    }

    /// What went between the ranks, for standard error: `None` in one process.
    pub(crate) fn traffic(&self) -> Option<String> {
        match self {
            Self::Local(_) => None,
            #[cfg(feature = "mpi")]
            Self::Distributed(d) => {
                let (batches, out, gathered) = d.traffic();
                Some(format!(
                    "mpi: {} ranks; {batches} batches, each 4 collectives (2 broadcasts, 2 gathers); {:.3} MB broadcast, {:.3} MB of results gathered",
                    d.size(),
                    out as f64 / 1e6,
                    gathered as f64 / 1e6
                ))
            }
        }
    }

    /// The problem to evaluate through.
    pub(crate) fn problem(&self) -> &dyn Problem {
        match self {
            Self::Local(p) => *p,
            #[cfg(feature = "mpi")]
            Self::Distributed(d) => d,
        }
    }
}
