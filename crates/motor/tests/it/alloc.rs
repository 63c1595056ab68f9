//! The per-sample work (`Motor::check`, `MotorCheck::add`, `report`,
//! `verdict` when it passes) allocates nothing (counted per thread by the
//! `allocation-counter` dev-dependency, so parallel tests do not interfere).

use tripod_motor::{Motor, MotorCheck};

#[test]
fn checking_samples_allocates_nothing() {
    let sg90 = Motor::from_servo(1.8, 0.10, 0.6).unwrap();
    let mut c = MotorCheck::uniform(sg90);
    let mut worst = f64::INFINITY;
    let mut samples = 0;
    let allocations = allocation_counter::measure(|| {
        for k in 0..10_000 {
            let t = k as f64 * 1e-3;
            let s = (t * 3.0).sin();
            let speeds = [[s, -s], [0.5 * s, 0.1], [-0.2, s]];
            let torques = [[0.03 * s, 0.01], [0.02, -0.01 * s], [0.04 * s, 0.0]];
            c.add(t, &speeds, &torques).unwrap();
            worst = worst.min(sg90.check(s, 0.1 * s).unwrap().margin);
        }
        let r = c.report();
        assert!(r.verdict().is_ok());
        samples = r.joints[0][0].samples;
    })
    .count_total;
    assert_eq!(allocations, 0, "allocations while checking samples");
    assert!(worst > 0.0 && samples == 10_000);
}
