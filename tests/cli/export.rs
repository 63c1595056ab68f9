//! `tripod export urdf`.

use super::*;

#[test]
fn export_urdf_to_stdout_or_a_file_and_a_failed_export_keeps_the_old_file() {
    let dir = tempdir("urdf");
    let text = stdout(&ok(&dir, &["export", "urdf"]));
    assert!(
        text.starts_with("<?xml") && text.contains("<robot name=\"hazra_hui_section_5\">"),
        "{text}"
    );
    assert_eq!(
        text,
        tripod_export::urdf(
            &tripod_config::paper_robot(),
            &tripod_export::UrdfOptions::default()
        )
        .unwrap()
    );
    ok(&dir, &["export", "urdf", "-o", "robot/tripod.urdf"]);
    assert_eq!(read(dir.join("robot/tripod.urdf")), text);
    let o = tripod(
        &dir,
        &["export", "urdf", "--effort", "2.5", "--velocity", "3"],
    );
    has(&stdout(&o), "effort=\"2.5\" velocity=\"3\"");

    paper_with(&dir, "bad.toml", "mass = 0.012", "mass = -1");
    let out = "robot/tripod.urdf";
    // Each error names what it refused.
    for (flags, code, what) in [
        ("bad.toml -o robot/tripod.urdf", 3, "bad.toml"),
        ("--effort 0 -o robot/tripod.urdf", 2, "--effort"),
        ("--velocity=nan -o robot/tripod.urdf", 2, "--velocity"),
        ("-o robot/tripod.urdf/x", 5, "robot/tripod.urdf/x"),
    ] {
        fails(&dir, code, &argv(&["export", "urdf"], flags), what);
        assert_eq!(read(dir.join(out)), text, "{flags}");
    }
    let left = names(&dir.join("robot"));
    assert_eq!(left.len(), 1, "no temporary files: {left:?}");
}
