//! The study layer's run loop against the bare tick loop, side by side
//! (issue 21: the control tick stays allocation-free and no slower). One
//! 6 s cycle of the paper's robot at 1 kHz (6001 ticks):
//! - `tripod_sim::run` into a preallocated buffer (the bare loop);
//! - the same by hand with the statistics and the support feet's slides
//!   (what the loop hands its observers);
//! - `Study::run` with the statistics as its observer (what `tripod
//!   report` and the checks run);
//!
//! and the cups config's cycle with the contact analysis at every sample,
//! by hand (tick, `contact_problem`, a warm `contact_solve` and safety
//! factor) and through `Study::run` with `Contacts::Stop`.
//!
//! Run: `cargo bench -p tripod-study --bench run_loop`

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tripod_sim::{Stats, Tick, TickData, tick};
use tripod_study::{Contacts, Study, contact_problem, contact_solve};

fn loops(c: &mut Criterion) {
    let paper = tripod_config::paper_robot();
    let cups = tripod_config::parse(
        "configs/hazra-hui-cups.toml",
        include_str!("../../../configs/hazra-hui-cups.toml"),
    )
    .unwrap();
    let rate = 1000.0;
    let mut grp = c.benchmark_group("run loop");
    grp.sample_size(20);

    let study = Study::new(&paper, 1).unwrap();
    let ctrl = study.controller();
    let n = ctrl.tick_count(rate).unwrap();
    let mut buf = vec![Tick::default(); n];
    let mut data = TickData::new();
    grp.bench_function("paper: bare tick loop into a buffer (6001 ticks)", |b| {
        b.iter(|| black_box(tripod_sim::run(ctrl, &mut data, rate, &mut buf).unwrap()))
    });
    grp.bench_function("paper: by hand, tick + Stats + slides (6001 ticks)", |b| {
        b.iter(|| {
            let (mut data, mut out) = (TickData::new(), Tick::default());
            let mut stats = Stats::default();
            for k in 0..n {
                let t = ctrl.tick_time(k, rate);
                tick(ctrl, &mut data, t, &mut out).unwrap();
                stats.add(&out);
                for i in 0..tripod_geometry::LEGS {
                    let leg = &out.gait.legs[i];
                    if leg.phase == tripod_gait::Phase::Support {
                        let c = ctrl.gait().contact(i, t).unwrap();
                        stats.add_slide(i, (leg.foot_world.xy() - c).norm());
                    }
                }
            }
            black_box(stats.ticks)
        })
    });
    grp.bench_function("paper: Study::run with Stats (6001 ticks)", |b| {
        b.iter(|| {
            let mut stats = Stats::default();
            study.run(rate, Contacts::Off, &mut [&mut stats]).unwrap();
            black_box(stats.ticks)
        })
    });

    let study = Study::new(&cups, 1).unwrap();
    let ctrl = study.controller();
    let st = cups.stability.unwrap();
    let mass = ctrl.dynamics().total_mass();
    grp.bench_function(
        "cups: by hand, tick + warm solve + safety factor (6001 ticks)",
        |b| {
            b.iter(|| {
                let (mut data, mut out) = (TickData::new(), Tick::default());
                let mut solver = tripod_contact::Solver::new();
                let mut worst = f64::INFINITY;
                for k in 0..n {
                    tick(ctrl, &mut data, ctrl.tick_time(k, rate), &mut out).unwrap();
                    let p = contact_problem(&st, mass, &out);
                    let sol = contact_solve(&mut solver, st.objective, &p, &out, ctrl.dynamics())
                        .unwrap();
                    black_box(&sol);
                    if let Ok(Some(tripod_contact::SafetyFactor::Finite(s))) =
                        solver.safety_factor(&p)
                    {
                        worst = worst.min(s);
                    }
                }
                black_box(worst)
            })
        },
    );
    grp.bench_function(
        "cups: Study::run with contacts and Stats (6001 ticks)",
        |b| {
            b.iter(|| {
                let mut stats = Stats::default();
                study.run(rate, Contacts::Stop, &mut [&mut stats]).unwrap();
                black_box(stats.ticks)
            })
        },
    );
    grp.finish();
}

criterion_group!(benches, loops);
criterion_main!(benches);
