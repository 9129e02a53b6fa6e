//! The writer's pieces against what `cocoex` 2.8.2 printed (the full files are compared
//! with `cocoex` in `python/tests/test_coco.py`).

use super::*;
use tmdopt_algorithms::EvaluationLog;

#[test]
fn numbers_are_printed_as_c_does() {
    assert_eq!(c_exp(19.03296074, 9, true), "+1.903296074e+01");
    assert_eq!(c_exp(-0.39449, 4, true), "-3.9449e-01");
    assert_eq!(c_exp(79.48, 12, false), "7.948000000000e+01");
    assert_eq!(c_exp(1e-8, 3, false), "1.000e-08");
    assert_eq!(c_exp(1.2e-120, 1, false), "1.2e-120");
    assert_eq!(c_exp(0.0, 9, true), "+0.000000000e+00");
    assert_eq!(c_exp(-0.0, 4, true), "-0.0000e+00");
}

/// The evaluations of a 2-D run's `.tdat` lines as `cocoex` wrote them (300 evaluations
/// of f1): ⌊10^(i/20)⌋ and 2·{1, 2, 5}·10^k.
#[test]
fn evaluation_triggers_are_cocos() {
    let mut run = CocoRun::new("bbob", 1, 2, 1, 0.0);
    let logged: Vec<u64> = (1..=79).filter(|&n| run.evaluation_trigger(n)).collect();
    assert_eq!(
        logged,
        [
            1, 2, 3, 4, 5, 6, 7, 8, 10, 11, 12, 14, 15, 17, 19, 20, 22, 25, 28, 31, 35, 39, 40, 44,
            50, 56, 63, 70, 79
        ]
    );
}

/// The first evaluation is always logged; then each improvement that passes one of 20
/// targets per decade; the last evaluation closes both files with the best point.
#[test]
fn target_lines_and_the_final_lines() {
    let mut run = CocoRun::new("bbob", 1, 2, 3, 10.0);
    let costs = [110.0, 109.0, 100.0, 120.0, 10.5, 10.49];
    for (i, c) in costs.iter().enumerate() {
        run.evaluated(i as u64 + 1, &[i as f64, 0.5], *c);
    }
    let d = run.finish().expect("evaluated");
    let evals: Vec<&str> = d
        .dat
        .lines()
        .map(|l| l.split(' ').next().unwrap())
        .collect();
    // 109 is within the first target band of 110 − 10 = 100 (exponent ceil(20·log10 99)
    // = 40 = that of 100): logged as the first trigger after the first evaluation; 100
    // (gap 90, exponent 40) is not; 10.5 (gap 0.5) is; 10.49 (gap 0.49, exponent −6 as
    // 0.5's) is not, and closes the file.
    assert_eq!(evals, ["1", "2", "5", "6"]);
    assert_eq!(
        d.dat.lines().last().unwrap(),
        "6 0 +4.900000000e-01 +1.049000000e+01 +1.049000000e+01 +5.0000e+00 +5.0000e-01"
    );
    assert_eq!(d.evaluations, 6);
    assert!((d.best_gap - 0.49).abs() < 1e-12);
    let exp = CocoExperiment {
        runs: vec![d],
        ..CocoExperiment::new("my alg", "info")
    };
    let files = exp.files();
    let info = &files["bbobexp_f1.info"];
    assert_eq!(
        info,
        "suite = 'bbob', funcId = 1, DIM = 2, Precision = 1.000e-08, algId = 'my_alg', coco_version = '2.8.2', logger = 'bbob', data_format = 'bbob-new2', settings = ''\n% info\ndata_f1/bbobexp_f1_DIM2.dat, 3:6|4.9e-01"
    );
    assert!(files["data_f1/bbobexp_f1_DIM2.rdat"].starts_with("% f evaluations"));
}

#[test]
fn a_return_to_a_function_starts_a_new_data_file() {
    let mut runs = Vec::new();
    for (f, inst) in [(1, 1), (8, 1), (1, 2)] {
        let mut r = CocoRun::new("bbob", f, 2, inst, 0.0);
        r.evaluated(1, &[0.0, 0.0], 1.0);
        runs.push(r.finish().unwrap());
    }
    let exp = CocoExperiment {
        runs,
        ..CocoExperiment::new("a", "")
    };
    let files = exp.files();
    assert!(files.contains_key("data_f1/bbobexp_f1_DIM2-0001.dat"));
    let info = &files["bbobexp_f1.info"];
    assert_eq!(info.lines().count(), 6, "{info}");
    assert!(info.ends_with("data_f1/bbobexp_f1_DIM2-0001.dat, 2:1|1.0e+00"));
}
