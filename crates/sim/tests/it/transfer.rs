//! The load-transfer phase (`gait.transfer_time`, docs/gait.md "Load
//! transfer"): the weights' schedule, and the torque steps at the phase
//! changes it removes.

use tripod_config::{RobotConfig, paper_robot, parse};
use tripod_gait::{Gait, GaitMode, GaitSample, Phase, smoothstep};
use tripod_geometry::{LEGS, Real};
use tripod_sim::{Controller, Tick, TickData, tick};

const ARC90: &str = include_str!("../../../../configs/hazra-hui-arc90.toml");
/// The transfer time of these tests, s (a tenth of the 2 s stage).
const TX: Real = 0.2;

fn with_transfer(mut cfg: RobotConfig, mode: GaitMode, tx: Real) -> RobotConfig {
    cfg.gait.mode = mode;
    cfg.gait.transfer_time = tx;
    cfg
}

fn ticks(cfg: &RobotConfig, cycles: usize, rate: Real) -> Vec<Tick> {
    let ctrl =
        Controller::new(&cfg.robot, &cfg.gait, &cfg.start, &cfg.dynamics, cycles).expect("ctrl");
    ctrl.gait().check(1e-2).expect("the gait passes its checks");
    let mut data = TickData::new();
    (0..ctrl.tick_count(rate).unwrap())
        .map(|k| {
            let mut out = Tick::default();
            tick(&ctrl, &mut data, ctrl.tick_time(k, rate), &mut out).unwrap();
            out
        })
        .collect()
}

/// The largest change between consecutive samples of `f` over the run, per
/// leg and joint, with the time it ends at.
fn largest_steps(
    run: &[Tick],
    f: impl Fn(&Tick, usize, usize) -> Real,
) -> [[(Real, Real); 2]; LEGS] {
    let mut m = [[(0.0, 0.0); 2]; LEGS];
    for w in run.windows(2) {
        for i in 0..LEGS {
            for j in 0..2 {
                let d = (f(&w[1], i, j) - f(&w[0], i, j)).abs();
                if d > m[i][j].0 {
                    m[i][j] = (d, w[1].gait.t);
                }
            }
        }
    }
    m
}

fn total(t: &Tick, i: usize, j: usize) -> Real {
    t.torques.legs[i].total[j]
}

fn foot(t: &Tick, i: usize, j: usize) -> Real {
    t.torques.legs[i].foot[j]
}

/// The parts of the torque that come from the leg's motion alone (all but
/// the foot's): their steps are the LSPB's acceleration steps, inherent.
fn motion(t: &Tick, i: usize, j: usize) -> Real {
    t.torques.legs[i].total[j] - t.torques.legs[i].foot[j]
}

fn max_of(m: &[[(Real, Real); 2]; LEGS]) -> Real {
    m.iter().flatten().map(|x| x.0).fold(0.0, Real::max)
}

#[test]
fn the_weights_follow_the_smooth_profile_and_stay_in_range() {
    let rate = 10_000.0;
    let dt = 1.0 / rate;
    let slope = 1.5; // the largest slope of 3u^2 - 2u^3
    assert!((smoothstep(0.5) - 0.5).abs() < 1e-15);
    assert!(((smoothstep(0.5 + 1e-7) - smoothstep(0.5 - 1e-7)) / 2e-7 - slope).abs() < 1e-6);
    for (name, cfg, cycles) in [
        (
            "fixed-feet",
            with_transfer(paper_robot(), GaitMode::FixedFeet, TX),
            2,
        ),
        (
            "paper",
            with_transfer(paper_robot(), GaitMode::Paper, TX),
            2,
        ),
        (
            "arc90",
            with_transfer(parse("arc90", ARC90).unwrap(), GaitMode::FixedFeet, TX),
            3,
        ),
    ] {
        let gait = Gait::new(&cfg.robot, &cfg.gait, &cfg.start, cycles).unwrap();
        assert_eq!(gait.transfer_time(), TX);
        assert!((gait.swing_time() - (gait.stage_time() - TX)).abs() < 1e-15);
        assert_eq!(gait.swing_profile().duration(), gait.swing_time());
        let n = (gait.duration() * rate).round() as usize;
        let mut prev = GaitSample::default();
        let mut s = GaitSample::default();
        let mut three_feet: usize = 0;
        for k in 0..=n {
            let t = (k as Real * dt).min(gait.duration());
            gait.sample(t, &mut s).unwrap();
            let mut support = 0.0;
            for (i, l) in s.legs.iter().enumerate() {
                assert!(
                    (0.0..=1.0).contains(&l.load),
                    "{name} t = {t}: leg {}: {}",
                    i + 1,
                    l.load
                );
                match l.phase {
                    Phase::Swing => assert_eq!(l.load, 0.0, "{name} t = {t}"),
                    Phase::Support => support += l.load,
                }
                if k > 0 {
                    let d = (l.load - prev.legs[i].load).abs();
                    assert!(
                        d <= slope * dt / TX * (1.0 + 1e-9),
                        "{name} t = {t}: leg {}'s weight moved {d}",
                        i + 1
                    );
                }
            }
            assert!(support >= 1.0 - 1e-12, "{name} t = {t}: {support}");
            let tau = t - (s.cycle * LEGS + s.stage) as Real * gait.stage_time();
            if tau < TX && t < gait.duration() {
                assert!(
                    s.legs.iter().all(|l| l.phase == Phase::Support),
                    "{name} t = {t}"
                );
                three_feet += 1;
            }
            prev = s;
        }
        // Every stage opens with its transfer.
        let want = LEGS * cycles * (TX * rate) as usize;
        assert!(
            three_feet.abs_diff(want) <= LEGS * cycles,
            "{name}: {three_feet} vs {want}"
        );
    }
}

#[test]
fn a_zero_transfer_time_is_the_instant_switch() {
    let cfg = paper_robot();
    assert_eq!(cfg.gait.transfer_time, 0.0);
    let gait = Gait::new(&cfg.robot, &cfg.gait, &cfg.start, 1).unwrap();
    assert_eq!(gait.swing_time(), gait.stage_time());
    let mut s = GaitSample::default();
    for k in 0..=600 {
        gait.sample(k as Real * 0.01, &mut s).unwrap();
        for l in &s.legs {
            let want = if l.phase == Phase::Swing { 0.0 } else { 1.0 };
            assert_eq!(l.load, want);
        }
    }
}

/// Issue 12's test: with load transfer on, no torque jumps by more than
/// one sample of the smooth profile allows (docs/gait.md "Load transfer").
#[test]
fn load_transfer_removes_the_torque_steps_at_the_phase_changes() {
    let rate = 1000.0;
    let dt = 1.0 / rate;
    let off = ticks(
        &with_transfer(paper_robot(), GaitMode::FixedFeet, 0.0),
        1,
        rate,
    );
    let on = ticks(
        &with_transfer(paper_robot(), GaitMode::FixedFeet, TX),
        1,
        rate,
    );
    // Without: leg 3's hip, a support leg throughout, steps by 0.048 N m at t = 2 s.
    let steps_off = largest_steps(&off, total);
    let (d, t) = steps_off[2][0];
    assert!(d > 0.045 && (t - 2.0).abs() < 1e-9, "{d} at {t}");
    let jump = max_of(&steps_off);
    // With: the foot torques pass from one distribution to the next (a
    // change of at most `jump`) along a profile of largest slope 1.5 / TX;
    // the factor 2 allows for two weights moving at once and the weighted
    // rule's nonlinearity in them. The motion parts' own steps (the LSPB's
    // acceleration steps) come on top.
    let steps_on = largest_steps(&on, total);
    let motion_on = max_of(&largest_steps(&on, motion));
    let bound = 2.0 * 1.5 * dt / TX * jump + motion_on;
    for i in 0..LEGS {
        for j in 0..2 {
            let (d, t) = steps_on[i][j];
            assert!(
                d <= bound,
                "leg {} joint {}: {d} at {t} > {bound}",
                i + 1,
                j + 1
            );
        }
    }
    // Leg 3's hip at t = 2 s, the example.
    let near = on
        .windows(2)
        .filter(|w| (w[1].gait.t - 2.0).abs() < 0.01)
        .map(|w| (w[1].torques.legs[2].total[0] - w[0].torques.legs[2].total[0]).abs())
        .fold(0.0, Real::max);
    assert!(near < 1e-3, "{near}");
    assert!(max_of(&steps_on) < 1e-3, "{}", max_of(&steps_on));
}

/// A step stays a step at a finer rate; a continuous torque's change per
/// sample halves with the sample time. The foot torques do the first
/// without the transfer and the second with it.
#[test]
fn with_load_transfer_the_foot_torques_are_continuous() {
    for (tx, continuous) in [(TX, true), (0.0, false)] {
        let cfg = with_transfer(paper_robot(), GaitMode::FixedFeet, tx);
        let a = largest_steps(&ticks(&cfg, 1, 1000.0), foot);
        let b = largest_steps(&ticks(&cfg, 1, 2000.0), foot);
        for i in 0..LEGS {
            for j in 0..2 {
                let ratio = b[i][j].0 / a[i][j].0;
                if continuous {
                    assert!(
                        ratio < 0.55,
                        "tx {tx}: leg {} joint {}: {ratio}",
                        i + 1,
                        j + 1
                    );
                } else if i == 2 {
                    // Leg 3 supports throughout: its steps are all the switch's.
                    assert!(
                        ratio > 0.95,
                        "tx {tx}: leg {} joint {}: {ratio}",
                        i + 1,
                        j + 1
                    );
                }
            }
        }
    }
}

#[test]
fn load_transfer_works_on_a_path() {
    let rate = 1000.0;
    let arc = parse("arc90", ARC90).unwrap();
    let off = ticks(&arc, 2, rate);
    let on = ticks(&with_transfer(arc, GaitMode::FixedFeet, TX), 2, rate);
    let (a, b) = (
        max_of(&largest_steps(&off, total)),
        max_of(&largest_steps(&on, total)),
    );
    assert!(b < a / 10.0, "off {a}, on {b}");
}

#[test]
fn a_tick_in_a_transfer_allocates_nothing() {
    let cfg = with_transfer(paper_robot(), GaitMode::FixedFeet, TX);
    let ctrl = Controller::new(&cfg.robot, &cfg.gait, &cfg.start, &cfg.dynamics, 1).unwrap();
    let mut data = TickData::new();
    let mut out = Tick::default();
    tick(&ctrl, &mut data, 0.0, &mut out).unwrap();
    let n = super::allocations_during(|| {
        for t in [0.05, 0.1, 2.1, 4.15, 4.2, 5.0] {
            tick(&ctrl, &mut data, t, &mut out).unwrap();
        }
    });
    assert_eq!(n, 0);
    // Mid-transfer of stage 3 (t = 4.1 s): three feet carry load.
    tick(&ctrl, &mut data, 4.1, &mut out).unwrap();
    assert!(
        out.torques.feet.iter().all(|f| f.norm() > 0.0),
        "{:?}",
        out.torques.feet
    );
}
