//! Placeholder: the control-tick benches (issue 6) are being written.
fn main() {}
