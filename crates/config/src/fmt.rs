//! Numbers and text the way a person reads them in a message.
//!
//! One place for how tripod's messages print a number and echo a string, so
//! that `1e300` is not printed with 301 digits, `-0` is not printed at all,
//! and a value holding a newline or an ANSI escape cannot break a one-line
//! error or colour a terminal.
//!
//! ```
//! use tripod_config::fmt::{number, text};
//! assert_eq!(number(0.04), "0.04");
//! assert_eq!(number(1e300), "1e300");
//! assert_eq!(number(f64::MAX), "1.798e308");
//! assert_eq!(number(-0.0), "0");
//! assert_eq!(text("robot.toml"), "robot.toml");
//! assert_eq!(text("a\nb"), "\"a\\nb\"");
//! ```

/// Magnitudes printed in plain decimal: from 1e-4 up to (not including) 1e9.
const PLAIN: std::ops::Range<f64> = 1e-4..1e9;

/// Significant digits kept for a huge or tiny number whose shortest
/// round-trip form is longer than that.
const SIGNIFICANT: usize = 4;

/// A number for a table or a report, formatted with whatever the format
/// spec asks (`{:9.4}`, `{:.4e}`, ...), but never as a negative zero: a
/// value that rounds to zero at the precision asked (`-1e-18` at `{:.6}`,
/// or `-0.0` itself) loses its minus sign (`0.000000`, not `-0.000000`).
///
/// ```
/// use tripod_config::fmt::Nz;
/// assert_eq!(format!("{:.6}", Nz(-1e-18)), "0.000000");
/// assert_eq!(format!("{:9.4}", Nz(-0.0)), "   0.0000");
/// assert_eq!(format!("{:.4e}", Nz(-0.0)), "0.0000e0");
/// assert_eq!(format!("{:.3}", Nz(-0.5)), "-0.500");
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Nz(pub f64);

impl Nz {
    fn emit(f: &mut std::fmt::Formatter<'_>, mut s: String) -> std::fmt::Result {
        // A zero mantissa (no digit 1-9 before any exponent) has no sign.
        let mantissa = s.split(['e', 'E']).next().unwrap_or("");
        if s.starts_with('-') && !mantissa.bytes().any(|b| (b'1'..=b'9').contains(&b)) {
            s.remove(0);
        }
        match f.width() {
            Some(w) if s.chars().count() < w => {
                let pad = " ".repeat(w - s.chars().count());
                match f.align() {
                    Some(std::fmt::Alignment::Left) => write!(f, "{s}{pad}"),
                    _ => write!(f, "{pad}{s}"),
                }
            }
            _ => f.write_str(&s),
        }
    }
}

impl std::fmt::Display for Nz {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = match f.precision() {
            Some(p) => format!("{:.*}", p, self.0),
            None => format!("{}", self.0),
        };
        Self::emit(f, s)
    }
}

impl std::fmt::LowerExp for Nz {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = match f.precision() {
            Some(p) => format!("{:.*e}", p, self.0),
            None => format!("{:e}", self.0),
        };
        Self::emit(f, s)
    }
}

/// `x` for a message.
///
/// - Ordinary magnitudes (1e-4 <= |x| < 1e9) and zero: the shortest decimal
///   that reads back to the same `f64` (`0.04`, `29.999999999999996`, `0`);
///   negative zero prints as `0`.
/// - Huge or tiny magnitudes: scientific, the shortest round-trip mantissa if
///   it has at most four significant digits (`1e300`, `5e-324`, `1.5e-7`),
///   otherwise four (`1.798e308`).
/// - `NaN`, `inf`, `-inf` as Rust spells them.
pub fn number(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() || PLAIN.contains(&x.abs()) {
        return format!("{x}");
    }
    let short = format!("{x:e}");
    let digits = short
        .split('e')
        .next()
        .unwrap_or("")
        .chars()
        .filter(char::is_ascii_digit)
        .count();
    if digits <= SIGNIFICANT {
        short
    } else {
        let rounded = format!("{x:.prec$e}", prec = SIGNIFICANT - 1);
        // Drop the trailing zeros of the mantissa: 1.500e-7 -> 1.5e-7.
        match rounded.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                let m = m.trim_end_matches('0').trim_end_matches('.');
                format!("{m}e{e}")
            }
            _ => rounded,
        }
    }
}

/// Several numbers for a message: `[0, -9.81]`.
pub fn numbers(xs: &[f64]) -> String {
    let parts: Vec<String> = xs.iter().map(|&x| number(x)).collect();
    format!("[{}]", parts.join(", "))
}

/// Whether `c` must not reach a terminal raw: control characters (newline,
/// escape, ...), the bidirectional-text overrides, and the noncharacters.
pub(crate) fn unsafe_char(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{200E}' | '\u{200F}' | '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}' | '\u{FEFF}'
        )
        || (c as u32 & 0xFFFE) == 0xFFFE
        || ('\u{FDD0}'..='\u{FDEF}').contains(&c)
}

/// A string echoed in a message (a file name, a key, a value): as it is when
/// it is non-empty and holds only printable characters and no quote or
/// leading/trailing space, otherwise quoted with Rust's escapes (`"a\nb"`,
/// `"\u{1b}[31m"`, `""`).
pub fn text(s: &str) -> String {
    let plain = !s.is_empty() && !s.chars().any(|c| unsafe_char(c) || c == '"') && s.trim() == s;
    if plain { s.to_string() } else { quoted(s) }
}

/// A string, always quoted, with `"` and `\\` escaped and every unsafe
/// character written as an escape.
pub fn quoted(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        if c == '"' || c == '\\' {
            out.push('\\');
            out.push(c);
        } else {
            push_escaped(&mut out, c);
        }
    }
    out.push('"');
    out
}

/// Pushes `c`, or its escape when it is unsafe.
fn push_escaped(out: &mut String, c: char) {
    match c {
        '\n' => out.push_str("\\n"),
        '\r' => out.push_str("\\r"),
        '\t' => out.push_str("\\t"),
        c if unsafe_char(c) => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
        c => out.push(c),
    }
}

/// `message` with every unsafe character escaped (`\n`, `\u{1b}`), the rest
/// as it is: for messages made by other crates (the TOML parser's) that may
/// echo parts of the input unquoted.
pub fn escape_unsafe(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    for c in message.chars() {
        push_escaped(&mut out, c);
    }
    out
}

/// A number as text that reads back to the same `f64`: the shortest
/// round-trip decimal, in exponent form below 1e-4 or from 1e15 on (so that
/// 1e-300 is not 300 zeros). For values a user may paste back (a command's
/// answer); [`number`] is the shorter form for messages.
pub fn exact(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else if (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Text for a terminal with every control character (newline, carriage
/// return, ESC of ANSI colour sequences, C1 controls) and bidirectional
/// override written as a visible escape (`\n`, `\r`, `\t`, `\u{1b}`): a
/// file name or a config string echoed in a message stays on one line and
/// cannot colour or rewrite the terminal. The one escaping rule for
/// terminal text ([`escape_unsafe`] is the same rule, always owned); XML
/// and HTML have [`markup`].
pub fn terminal(s: &str) -> std::borrow::Cow<'_, str> {
    if !s.chars().any(unsafe_char) {
        return std::borrow::Cow::Borrowed(s);
    }
    std::borrow::Cow::Owned(escape_unsafe(s))
}

/// [`terminal`] for text of several lines: each line escaped, the newlines kept.
pub fn terminal_lines(s: &str) -> String {
    s.split('\n')
        .map(|l| terminal(l).into_owned())
        .collect::<Vec<_>>()
        .join("\n")
}

/// Whether XML 1.0 allows `c` in a document at all (its `Char`
/// production): tab, newline, carriage return, and U+0020 to U+10FFFF less
/// the surrogates (which a Rust `char` never is), U+FFFE and U+FFFF.
pub fn xml_allowed(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r' | '\u{20}'..='\u{D7FF}' | '\u{E000}'..='\u{FFFD}' | '\u{10000}'..)
}

/// `s` escaped for XML and HTML text and attribute values alike (SVG, the
/// HTML report, URDF, MJCF): `& < > " '` as `&amp; &lt; &gt; &quot; &#39;`
/// (the numeric form, which HTML 4 knows too); every control character
/// (C0, DEL, C1, and the tab and line breaks an attribute would fold
/// anyway) becomes a space; U+FFFE, U+FFFF and every other character XML
/// 1.0 forbids are dropped.
///
/// ```
/// use tripod_config::fmt::markup;
/// assert_eq!(markup("<&\"'>"), "&lt;&amp;&quot;&#39;&gt;");
/// assert_eq!(markup("a\u{1b}[1m\tb\u{FFFE}"), "a [1m b");
/// ```
pub fn markup(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c if c.is_control() => out.push(' '),
            c if !xml_allowed(c) => {}
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn terminal_makes_controls_visible_and_leaves_the_rest() {
        assert_eq!(terminal("plain é"), "plain é");
        assert_eq!(terminal("a\nb\rc\td"), "a\\nb\\rc\\td");
        assert_eq!(terminal("\u{1b}[31mred"), "\\u{1b}[31mred");
        assert_eq!(terminal("\u{9b}x\u{202e}"), "\\u{9b}x\\u{202e}");
        assert_eq!(terminal_lines("a\u{1b}\nb"), "a\\u{1b}\nb");
        assert_eq!(exact(1e-300), "1e-300");
        assert_eq!(exact(0.25), "0.25");
    }

    #[test]
    fn markup_escapes_drops_forbidden_characters_and_blanks_controls() {
        assert_eq!(markup("a\u{FFFE}\u{FFFF}b"), "ab");
        assert_eq!(markup("a\u{0}\u{1b}[1m\tb\n"), "a  [1m b ");
        assert_eq!(markup("<&\"'>"), "&lt;&amp;&quot;&#39;&gt;");
        assert_eq!(markup("Hazra & Hui \u{1F980}"), "Hazra &amp; Hui \u{1F980}");
    }

    #[test]
    fn numbers_read_as_a_person_reads_them() {
        for (x, s) in [
            (0.0, "0"),
            (-0.0, "0"),
            (0.12, "0.12"),
            (-9.81, "-9.81"),
            (100.0, "100"),
            (1.0 / 3.0, "0.3333333333333333"),
            (29.999999999999996, "29.999999999999996"),
            (1e-4, "0.0001"),
            (123456789.0, "123456789"),
            (1e9, "1e9"),
            (1e300, "1e300"),
            (-1e300, "-1e300"),
            (5e-324, "5e-324"),
            (1.5e-7, "1.5e-7"),
            (f64::MAX, "1.798e308"),
            (f64::MIN_POSITIVE, "2.225e-308"),
            (1.0000001e-5, "1e-5"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            assert_eq!(number(x), s, "{x:e}");
        }
        assert_eq!(numbers(&[0.0, -9.81, 1e300]), "[0, -9.81, 1e300]");
    }

    #[test]
    fn short_forms_stay_short_and_round_trip_when_short() {
        for x in [1e-300, 2.5e-10, 7e20, 1.25e12] {
            let s = number(x);
            assert!(s.len() <= 10, "{s}");
            assert_eq!(s.parse::<f64>().unwrap(), x, "{s}");
        }
    }

    #[test]
    fn text_is_echoed_safely() {
        assert_eq!(text("robot.toml"), "robot.toml");
        assert_eq!(text("my robot"), "my robot");
        assert_eq!(text(""), "\"\"");
        assert_eq!(text("a\nb"), "\"a\\nb\"");
        assert_eq!(text("\u{1b}[31mred"), "\"\\u{1b}[31mred\"");
        assert_eq!(text("say \"hi\""), "\"say \\\"hi\\\"\"");
        assert_eq!(text(" x"), "\" x\"");
        let bidi = text("a\u{202E}b");
        assert!(
            !bidi.contains('\u{202E}') && bidi.contains("\\u{202e}"),
            "{bidi}"
        );
        let non = text("a\u{FFFF}b");
        assert!(!non.contains('\u{FFFF}'), "{non}");
        assert_eq!(
            escape_unsafe("unknown variant `a\nb`"),
            "unknown variant `a\\nb`"
        );
        assert_eq!(escape_unsafe("plain"), "plain");
        assert!(!escape_unsafe("x\u{1b}y").contains('\u{1b}'));
    }
}
