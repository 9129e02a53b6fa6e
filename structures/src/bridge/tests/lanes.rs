//! Several designs through one crossing at once ([`Crossing::d_max_batch`]) against the
//! one-design kernel ([`Crossing::d_max`]).
//!
//! Why bit for bit: a population is evaluated in batches whose make-up depends on the
//! population size, on the padding of the last batch and, under MPI, on how many ranks
//! share it. A design's cost must not depend on any of that (the same seed gives the
//! same run on any thread count and any number of ranks), so every lane must perform
//! exactly the one-design kernel's floating-point operations. Equal bits, not a
//! tolerance, is the only check that says so.

use super::super::beam::{Basis, BeamParams, Modes};
use super::super::system::{Contact, Crossing, Simd, Tmd, LANES};
use super::paper_crossing;

fn crossing(modes: Option<Modes>, speed: f64, seed: u64) -> Crossing {
    let beam = BeamParams {
        basis: modes.map_or(Basis::Default, Basis::Modes),
        ..BeamParams::default()
    };
    paper_crossing(beam, seed, speed, 2e-3)
}

/// `n` different designs on `nodes` (k around the first mode's tuning, c, masses varied).
fn designs(nodes: &[usize], n: usize) -> Vec<Vec<Tmd>> {
    (0..n)
        .map(|i| {
            let f = 1.0 + 0.07 * i as f64;
            nodes
                .iter()
                .enumerate()
                .map(|(j, &node)| Tmd {
                    at: node,
                    mass: 1499.4 * (1.0 + 0.1 * j as f64) * f,
                    k: 1.7e7 / nodes.len() as f64 * f * f,
                    c: 8.0e4 / nodes.len() as f64 / f,
                })
                .collect()
        })
        .collect()
}

/// Both builds of the kernel (AVX2 where this CPU has it, and the portable one) give
/// every design the one-design kernel's bits.
fn assert_same_bits(crossing: &Crossing, designs: &[Vec<Tmd>]) {
    for simd in [Simd::Detect, Simd::Portable] {
        let batch = crossing.d_max_batch_with(designs, simd);
        assert_eq!(batch.len(), designs.len());
        for (i, (got, tmds)) in batch.iter().zip(designs).enumerate() {
            let want = crossing.d_max(tmds).unwrap();
            let got = *got.as_ref().unwrap();
            assert_eq!(
                got.to_bits(),
                want.to_bits(),
                "{simd:?}: design {i} of {}: batch {got:e}, alone {want:e}",
                designs.len()
            );
        }
    }
}

#[test]
fn every_lane_is_the_one_design_kernel_bit_for_bit() {
    // The default basis (static correction on), every mode (the Woodbury couplings from
    // the table of every free DOF) and three modes; both speeds of the case study;
    // none, one and three TMDs; batches of one, a short one, a full one and more than
    // two (padding, several chunks).
    for modes in [None, Some(Modes::All), Some(Modes::Lowest(3))] {
        for speed in [25.0, 13.89] {
            let c = crossing(modes, speed, 3);
            for nodes in [&[][..], &[18], &[15, 18, 21]] {
                for n in [1, 3, LANES, 2 * LANES + 1] {
                    assert_same_bits(&c, &designs(nodes, n));
                }
            }
        }
    }
}

#[test]
fn designs_with_other_nodes_and_bad_designs_in_one_batch() {
    let c = crossing(None, 25.0, 4);
    let mut all = designs(&[18], 3);
    all.insert(1, designs(&[12, 24], 1).remove(0));
    all.push(designs(&[12, 24], 2).remove(1));
    assert_same_bits(&c, &all);
    // A design on a support node is refused with the one-design kernel's error, and its
    // neighbours are unaffected.
    let mut bad = all.clone();
    bad[2][0].at = 1;
    let got = c.d_max_batch(&bad);
    let want = c.d_max(&bad[2]).unwrap_err().to_string();
    assert_eq!(got[2].as_ref().unwrap_err().to_string(), want);
    for i in [0, 1, 3, 4] {
        assert_eq!(
            got[i].as_ref().unwrap().to_bits(),
            c.d_max(&bad[i]).unwrap().to_bits()
        );
    }
}

#[test]
fn unilateral_contact_runs_each_design_alone() {
    let c = crossing(None, 25.0, 5).with_contact(Contact::Unilateral);
    assert_same_bits(&c, &designs(&[15, 18, 21], LANES + 2));
}
