//! Text that is valid inside XML 1.0 attributes and comments, numbers that
//! read back exactly, and plain identifiers.

use tripod_geometry::Real;

use tripod_config::fmt::markup;

/// `s` made safe inside an XML comment: escaped as
/// [`tripod_config::fmt::markup`] does, no `--`
/// and no trailing `-` (a comment may hold neither), followed by a space.
pub fn comment(s: &str) -> String {
    let mut out = markup(s);
    while out.contains("--") {
        out = out.replace("--", "- -");
    }
    out.push(' ');
    out
}

/// A plain identifier made from `name`: ASCII letters and digits in lower
/// case, every run of other characters one `_`, no `_` at either end;
/// `tripod` when nothing is left, prefixed `tripod_` when it would start
/// with a digit. `"Hazra & Hui (Section 5)"` is `hazra_hui_section_5`.
pub fn identifier(name: &str) -> String {
    let mut out = String::new();
    let mut gap = false;
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            if gap && !out.is_empty() {
                out.push('_');
            }
            gap = false;
            out.push(c.to_ascii_lowercase());
        } else {
            gap = true;
        }
    }
    if out.is_empty() {
        "tripod".to_string()
    } else if out.starts_with(|c: char| c.is_ascii_digit()) {
        format!("tripod_{out}")
    } else {
        out
    }
}

/// A number as text that reads back to the same `f64`: the shortest
/// round-trip decimal, in exponent form below 1e-4 or from 1e15 on (so that
/// 1e-300 is not 300 zeros); `-0` is written `0`. The config's
/// [`tripod_config::fmt::exact`], the one rule for such numbers.
pub fn num(x: Real) -> String {
    tripod_config::fmt::exact(x)
}

/// A number for a person (comments): rounded to 9 decimals, so that
/// 29.999999999999996 reads 30.
pub fn readable(x: Real) -> String {
    num((x * 1e9).round() / 1e9)
}

/// Three numbers separated by spaces.
pub fn num3(v: [Real; 3]) -> String {
    format!("{} {} {}", num(v[0]), num(v[1]), num(v[2]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identifiers_are_plain() {
        assert_eq!(identifier("Hazra & Hui (Section 5)"), "hazra_hui_section_5");
        assert_eq!(identifier("  "), "tripod");
        assert_eq!(identifier("3 legs"), "tripod_3_legs");
        assert_eq!(identifier("a\u{FFFE}b"), "a_b");
    }

    #[test]
    fn comments_hold_no_double_dash() {
        assert_eq!(comment("a--b-"), "a- -b- ");
        assert_eq!(comment("---"), "- - - ");
    }

    #[test]
    fn numbers_read_back() {
        for x in [0.1, 1.0 / 3.0, 1e-300, -2.5e20, 0.12 / (2.0 * 3f64.sqrt())] {
            assert_eq!(num(x).parse::<f64>().unwrap(), x);
        }
        assert_eq!(num(-0.0), "0");
    }
}
