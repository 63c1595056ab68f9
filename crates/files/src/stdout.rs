//! The answer on stdout and JSON with tidy numbers.

use super::*;

pub(crate) fn emit_bytes(out: &mut dyn Write, bytes: &[u8]) -> Result<(), Error> {
    out.write_all(bytes)
        .and_then(|()| out.flush())
        .map_err(|cause| out_err(Path::new("<stdout>"), cause))
}

/// Writes a command's answer to `out` (stdout for the binary); a closed or
/// failing stdout (`tripod ... | head`) is an [`Error::Output`] naming
/// `<stdout>`, never a panic as `print!` would give.
pub fn emit(out: &mut dyn Write, text: &str) -> Result<(), Error> {
    emit_bytes(out, text.as_bytes())
}

/// `value` as pretty-printed JSON and a newline, its numbers made for a
/// reader ([`tidy_json`]).
pub fn json<T: serde::Serialize>(value: &T) -> Result<String, Error> {
    let err = |e: serde_json::Error| Error::Output {
        path: PathBuf::from("<stdout>"),
        cause: std::io::Error::other(e),
    };
    let mut v = serde_json::to_value(value).map_err(err)?;
    tidy_json(&mut v, false);
    let mut text = serde_json::to_string_pretty(&v).map_err(err)?;
    text.push('\n');
    Ok(text)
}

/// `x` rounded to 12 significant digits: an angle converted from radians
/// (`29.999999999999996`) reads as the degrees the config gave (`30`).
/// Twelve digits keep 1e-10 deg, far below any angle tripod computes to.
pub fn round12(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{x:.11e}").parse().unwrap_or(x)
}

/// The numbers of a JSON answer as a reader should see them (docs/cli.md,
/// "Numbers"): a negative zero is written `0`, and a field whose name ends
/// in `_deg` (or an array under one) is rounded by [`round12`].
pub fn tidy_json(v: &mut serde_json::Value, deg: bool) {
    match v {
        serde_json::Value::Number(n) => {
            if let Some(x) = n.as_f64().filter(|_| n.is_f64()) {
                let y = if deg { round12(x) } else { x };
                let y = if y == 0.0 { 0.0 } else { y };
                if let Some(m) = serde_json::Number::from_f64(y) {
                    *n = m;
                }
            }
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(|x| tidy_json(x, deg)),
        serde_json::Value::Object(o) => {
            for (k, x) in o.iter_mut() {
                tidy_json(x, deg || k.ends_with("_deg"));
            }
        }
        _ => {}
    }
}
