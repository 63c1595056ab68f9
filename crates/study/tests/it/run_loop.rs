//! The run loop's contract (crates/study/src/run.rs): every sample once, in
//! time order, the same samples as the control tick's grid; the contact
//! analysis of each sample computed once and shared by every observer; a
//! fall stops the run or is marked; no allocation per sample.

use tripod_study::{Contacts, Error, Frame, RunStability, Study};

fn cups() -> tripod_config::RobotConfig {
    tripod_config::parse(
        "configs/hazra-hui-cups.toml",
        include_str!("../../../../configs/hazra-hui-cups.toml"),
    )
    .unwrap()
}

#[test]
fn every_observer_sees_every_sample_once_in_time_order() {
    let cfg = cups();
    let study = Study::new(&cfg, 1).unwrap();
    let ctrl = study.controller();
    let rate = 1000.0;
    let n = ctrl.tick_count(rate).unwrap();
    let (mut times, mut stages) = (Vec::new(), [0usize; 3]);
    let mut first = |f: &Frame<'_>| -> Result<(), Error> {
        assert_eq!(f.index, times.len());
        assert_eq!(f.time, ctrl.tick_time(f.index, rate));
        assert_eq!(f.tick.gait.t, f.time);
        assert!(f.on_wall.is_some(), "the contact analysis at {}", f.time);
        times.push(f.time);
        stages[f.stage - 1] += 1;
        Ok(())
    };
    let mut problems = Vec::new();
    let mut second = |f: &Frame<'_>| -> Result<(), Error> {
        problems.push(*f.on_wall.unwrap().problem);
        Ok(())
    };
    let ran = study
        .run(rate, Contacts::Stop, &mut [&mut first, &mut second])
        .unwrap();
    assert_eq!((ran.samples, ran.falling), (n, 0));
    assert_eq!(times.len(), n);
    assert!(times.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(stages, [2000, 2000, 2001]);
    // The shared analysis is the one the tick gives.
    let (mut data, mut tick) = (tripod_sim::TickData::new(), tripod_sim::Tick::default());
    let mass = ctrl.dynamics().total_mass();
    for (k, p) in problems.iter().enumerate().step_by(500) {
        tripod_sim::tick(ctrl, &mut data, times[k], &mut tick).unwrap();
        let q = tripod_study::contact_problem(&cfg.stability.unwrap(), mass, &tick);
        assert_eq!(p.required, q.required, "t = {}", times[k]);
    }
}

#[test]
fn an_observer_error_ends_the_run_and_no_later_sample_is_seen() {
    let cfg = tripod_config::paper_robot();
    let study = Study::new(&cfg, 1).unwrap();
    let mut seen = 0;
    let mut stop_at_10 = |f: &Frame<'_>| -> Result<(), Error> {
        seen += 1;
        if f.index == 10 {
            return Err(Error::Argument {
                arg: "test",
                message: "stop".into(),
            });
        }
        Ok(())
    };
    let mut after = 0;
    let mut later = |_: &Frame<'_>| -> Result<(), Error> {
        after += 1;
        Ok(())
    };
    let e = study
        .run(100.0, Contacts::Off, &mut [&mut stop_at_10, &mut later])
        .unwrap_err();
    assert!(e.to_string().contains("stop"), "{e}");
    assert_eq!((seen, after), (11, 10));
}

/// Point feet tip at the first two-foot instant: `Stop` ends the run with
/// the fall's line before any observer sees that sample; `Mark` shows it.
#[test]
fn a_fall_stops_the_run_or_is_marked() {
    let text = include_str!("../../../../configs/hazra-hui-cups.toml")
        .replace("model = \"suction-cup\"", "model = \"point\"")
        .replace("radius = 0.01\n", "")
        .replace("holding_force = 20.0\n", "");
    let cfg = tripod_config::parse("point.toml", &text).unwrap();
    let study = Study::new(&cfg, 1).unwrap();
    let mut seen = 0;
    let mut count = |_: &Frame<'_>| -> Result<(), Error> {
        seen += 1;
        Ok(())
    };
    let e = study
        .run(100.0, Contacts::Stop, &mut [&mut count])
        .unwrap_err();
    assert!(
        e.to_string()
            .contains("t = 0.000 s, stage 1: falls by tip about the support line"),
        "{e}"
    );
    assert_eq!(seen, 0);
    let mut worst = RunStability::new(cfg.stability.as_ref().unwrap());
    let ran = study.run(100.0, Contacts::Mark, &mut [&mut worst]).unwrap();
    assert_eq!(ran.falling, worst.falling_samples);
    // Point feet on two feet tip at every sample: each one is observed.
    assert_eq!(ran.falling, ran.samples);
    assert_eq!(worst.samples, ran.samples);
    assert!(
        worst
            .first_fall
            .as_deref()
            .unwrap()
            .starts_with("t = 0.000 s, stage 1")
    );
}

/// The loop with the contact analysis and the statistics allocates nothing
/// per sample: a whole 1 kHz cycle of the cups config, set-up included.
#[test]
fn a_run_with_the_contact_analysis_allocates_nothing() {
    let cfg = cups();
    let study = Study::new(&cfg, 1).unwrap();
    let mut stats = tripod_sim::Stats::default();
    let mut ran = None;
    let allocations = allocation_counter::measure(|| {
        ran = Some(study.run(1000.0, Contacts::Stop, &mut [&mut stats]));
    })
    .count_total;
    assert_eq!(allocations, 0);
    assert_eq!(ran.unwrap().unwrap().samples, 6001);
    assert_eq!(stats.ticks, 6001);
}
