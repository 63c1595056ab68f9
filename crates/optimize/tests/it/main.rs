//! Tests of tripod-optimize: reproducibility, feasibility of the result, and
//! problems with a known optimum (inside, on a bound, behind an infeasible
//! region, a 1-D problem against a fine grid, discrete choices); and, in
//! `duplicates`, the duplicated crates its dependencies bring.

use tripod_optimize::{Error, Infeasible, Options, Point, Problem, Solution, minimize};

mod duplicates;

fn square(lo: f64, hi: f64) -> Problem {
    Problem::new()
        .variable("x", lo, hi)
        .unwrap()
        .variable("y", lo, hi)
        .unwrap()
}

fn run<F>(p: &Problem, f: F, o: &Options) -> Solution
where
    F: Fn(&Point<'_>) -> Result<f64, Infeasible> + Sync,
{
    minimize(p, f, o, |_| {}).unwrap()
}

fn bowl(p: &Point<'_>) -> Result<f64, Infeasible> {
    Ok((p.x[0] - 0.3).powi(2)
        + 3.0 * (p.x[1] - 0.7).powi(2)
        + 0.5 * (p.x[0] - 0.3) * (p.x[1] - 0.7))
}

#[test]
fn quadratic_with_the_optimum_inside() {
    let s = run(&square(0.0, 1.0), bowl, &Options::default());
    assert!(
        (s.x[0] - 0.3).abs() < 1e-6 && (s.x[1] - 0.7).abs() < 1e-6,
        "{:?}",
        s.x
    );
    assert!(s.value < 1e-11, "{}", s.value);
}

#[test]
fn quadratic_with_the_optimum_on_a_bound() {
    // Unconstrained optimum (0.3, 1.7) lies above y <= 1: the bounded one is
    // at y = 1, x = 0.3 - 0.25 (1 - 1.7) = 0.475 (d/dx = 0 on the bound).
    let f = |p: &Point<'_>| -> Result<f64, Infeasible> {
        let (dx, dy) = (p.x[0] - 0.3, p.x[1] - 1.7);
        Ok(dx * dx + 3.0 * dy * dy + 0.5 * dx * dy)
    };
    let s = run(&square(0.0, 1.0), f, &Options::default());
    assert!(s.x[1] <= 1.0 && (s.x[1] - 1.0).abs() < 1e-7, "{:?}", s.x);
    assert!((s.x[0] - 0.475).abs() < 1e-5, "{:?}", s.x);
}

#[test]
fn infeasible_disk_around_the_unconstrained_optimum() {
    // min (x-1)^2 + 4 (y-1)^2, infeasible within r = 0.5 of (1, 1): the
    // constrained optimum is r^2 = 0.25 at (1 -+ r, 1).
    let r = 0.5;
    let f = |p: &Point<'_>| {
        let (dx, dy) = (p.x[0] - 1.0, p.x[1] - 1.0);
        let d = (dx * dx + dy * dy).sqrt();
        if d < r {
            Err(Infeasible::new(format!("within {d} of (1, 1)"), r - d))
        } else {
            Ok(dx * dx + 4.0 * dy * dy)
        }
    };
    let s = run(&square(-2.0, 3.0), f, &Options::default());
    let d = ((s.x[0] - 1.0).powi(2) + (s.x[1] - 1.0).powi(2)).sqrt();
    assert!(d >= r, "returned an infeasible point at distance {d}");
    assert!((s.value - 0.25).abs() < 1e-6, "{} at {:?}", s.value, s.x);
    assert!(
        ((s.x[0] - 1.0).abs() - r).abs() < 1e-3 && (s.x[1] - 1.0).abs() < 1e-3,
        "{:?}",
        s.x
    );
    assert!(s.infeasible > 0, "the search met the infeasible region");
}

#[test]
fn never_returns_an_infeasible_point() {
    // Feasible only in a thin band and outside a box near the optimum.
    let feasible = |x: f64, y: f64| (x + y - 0.6).abs() < 0.05 && !(x > 0.25 && x < 0.35);
    let f = |p: &Point<'_>| {
        if feasible(p.x[0], p.x[1]) {
            bowl(p)
        } else {
            Err(Infeasible::new(
                "outside the band",
                (p.x[0] + p.x[1] - 0.6).abs(),
            ))
        }
    };
    for seed in 1..=5 {
        let o = Options {
            seed,
            max_evaluations: 600,
            ..Options::default()
        };
        let s = run(&square(0.0, 1.0), f, &o);
        assert!(feasible(s.x[0], s.x[1]), "seed {seed}: {:?}", s.x);
    }
}

#[test]
fn same_seed_same_result_serial_or_parallel() {
    let o = Options {
        seed: 42,
        max_evaluations: 500,
        ..Options::default()
    };
    let a = run(&square(0.0, 1.0), bowl, &o);
    let b = run(&square(0.0, 1.0), bowl, &o);
    assert_eq!(a, b);
    let c = run(
        &square(0.0, 1.0),
        bowl,
        &Options {
            parallel: false,
            ..o
        },
    );
    assert_eq!(a, c, "parallel evaluation changes nothing");
    let d = run(&square(0.0, 1.0), bowl, &Options { seed: 43, ..o });
    assert_ne!(a.history, d.history, "another seed takes another path");
}

#[test]
fn one_dimensional_problem_against_a_fine_grid() {
    // Several local minima on [0, 4]; start in the basin of a worse one.
    let g = |x: f64| (3.0 * x).sin() + 0.3 * x + 0.1 * (7.0 * x).cos();
    let p = Problem::new().variable_from("x", 0.0, 4.0, 3.2).unwrap();
    let s = run(&p, |p: &Point<'_>| Ok(g(p.x[0])), &Options::default());
    let n = 400_000;
    let (xg, fg) = (0..=n)
        .map(|k| 4.0 * k as f64 / n as f64)
        .map(|x| (x, g(x)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    // The grid's step is 1e-5: the optimum lies within it of xg.
    assert!((s.x[0] - xg).abs() < 2e-5, "{} vs grid {xg}", s.x[0]);
    assert!(s.value <= fg + 1e-12, "{} vs grid {fg}", s.value);
}

#[test]
fn discrete_choices_are_enumerated() {
    // Option 1 of "a" and option 0 of "b" give the lowest floor.
    let floors = [[3.0, 2.0], [1.0, 4.0]];
    let p = Problem::new()
        .variable("x", -1.0, 1.0)
        .unwrap()
        .choice("a", &["positive", "negative"])
        .unwrap()
        .choice("b", &["positive", "negative"])
        .unwrap();
    assert_eq!(p.combinations(), 4);
    assert_eq!(p.combination(1), vec![1, 0]);
    let f = |pt: &Point<'_>| Ok(floors[pt.choices[0]][pt.choices[1]] + (pt.x[0] - 0.2).powi(2));
    let mut calls = 0;
    let mut last = 0;
    let s = minimize(
        &p,
        f,
        &Options {
            max_evaluations: 300,
            ..Options::default()
        },
        |pr| {
            calls += 1;
            assert!(pr.evaluations >= last && pr.budget == 1200);
            last = pr.evaluations;
        },
    )
    .unwrap();
    assert_eq!(s.choices, vec![1, 0]);
    assert!((s.value - 1.0).abs() < 1e-9 && (s.x[0] - 0.2).abs() < 1e-4);
    assert!(calls > 4 && s.history.len() == calls);
    assert!(s.evaluations <= 4 * (300 + 32) + 1, "{}", s.evaluations);
}

#[test]
fn errors_name_what_is_wrong() {
    let e = Problem::new()
        .variable("stroke", 0.1, 0.1)
        .unwrap_err()
        .to_string();
    assert!(e.contains("stroke") && e.contains("lower < upper"), "{e}");
    let e = Problem::new()
        .variable("k", f64::NAN, 1.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("finite"), "{e}");
    let e = Problem::new()
        .variable_from("k", 0.0, 1.0, 2.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("start 2 outside [0, 1]"), "{e}");
    let e = square(0.0, 1.0)
        .variable("x", 0.0, 1.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("used twice"), "{e}");
    let none = |_: &Point<'_>| -> Result<f64, Infeasible> {
        Err(Infeasible::new("leg 2 out of reach", 1.0))
    };
    let o = Options {
        max_evaluations: 50,
        restarts: 0,
        ..Options::default()
    };
    match minimize(&square(0.0, 1.0), none, &o, |_| {}) {
        Err(Error::NoFeasiblePoint {
            reason,
            evaluations,
        }) => {
            assert_eq!(reason, "leg 2 out of reach");
            assert!(evaluations >= 50);
        }
        other => panic!("{other:?}"),
    }
    let bad = Options {
        tolerance: 0.0,
        ..Options::default()
    };
    let e = minimize(&square(0.0, 1.0), bowl, &bad, |_| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("tolerance"), "{e}");
    assert!(matches!(
        minimize(&Problem::new(), bowl, &Options::default(), |_| {}),
        Err(Error::Empty)
    ));
}
