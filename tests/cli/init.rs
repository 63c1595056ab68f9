//! `tripod init`: the embedded, commented config, never over an existing file
//! unless `--force`.

use super::*;

#[test]
fn init_writes_the_commented_config_and_refuses_to_overwrite() {
    let dir = tempdir("init");
    has(&stdout(&ok(&dir, &["init"])), "wrote tripod.toml");
    let written = read(dir.join("tripod.toml"));
    assert_eq!(written, read(paper_config()));
    assert!(
        written
            .lines()
            .filter(|l| l.trim_start().starts_with('#'))
            .count()
            > 20
    );
    // It is a config tripod takes, the paper's robot.
    let a = tripod(&dir, &["check", "tripod.toml", "--format", "json"]);
    let b = tripod(&dir, &["check", "--format", "json"]);
    let (mut a, mut b) = (json(&a), json(&b));
    a["source"] = serde_json::Value::Null;
    b["source"] = serde_json::Value::Null;
    assert_eq!(a, b);
    // An existing file is kept, exit 5, whatever it holds.
    std::fs::write(dir.join("mine.toml"), "my own").unwrap();
    let o = exits(&dir, 5, &["init", "mine.toml"]);
    has(
        &stderr(&o),
        "mine.toml: cannot write: exists (use --force to replace it)",
    );
    assert_eq!(read(dir.join("mine.toml")), "my own");
    ok(&dir, &["init", "mine.toml", "--force"]);
    assert_eq!(read(dir.join("mine.toml")), written);
    // `-` is stdout; a new folder is created.
    let o = tripod(&dir, &["init", "-"]);
    assert_eq!(stdout(&o), written);
    ok(&dir, &["init", "sub/dir/robot.toml"]);
    let left = hidden(&dir);
    assert!(left.is_empty(), "{left:?}");
}
