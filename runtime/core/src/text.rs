//! Text that came from inputs (vehicle and testcase names, descriptions,
//! the name and description a WebAssembly model reports about itself) on
//! its way to a terminal, a Markdown file or markup. The loader refuses
//! control characters in names; these functions are the second line, for
//! every place such text is shown, so nothing a file or a guest says can
//! move a cursor, retitle a terminal, break XML or inject HTML. No IO.

use std::fmt::Write;

/// C0 controls, DEL and C1 controls (Unicode category Cc).
pub fn is_control(c: char) -> bool {
    c.is_control()
}

/// Index (in characters) and value of the first control character that
/// is not in `allowed`.
pub fn first_control(s: &str, allowed: &[char]) -> Option<(usize, char)> {
    s.chars().enumerate().find(|&(_, c)| is_control(c) && !allowed.contains(&c))
}

/// Characters a terminal acts on or does not show: the controls above,
/// zero-width and bidirectional formatting marks (which reorder or hide
/// text), and the byte-order mark.
pub fn is_unprintable(c: char) -> bool {
    is_control(c) || matches!(c, '\u{200b}'..='\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}' | '\u{feff}')
}

fn push_visible(out: &mut String, c: char) {
    match c {
        '\0' => out.push_str("\\0"),
        '\t' => out.push_str("\\t"),
        '\r' => out.push_str("\\r"),
        '\n' => out.push_str("\\n"),
        c => {
            let _ = write!(out, "\\u{{{:x}}}", u32::from(c));
        }
    }
}

/// At most `max_chars` characters of `text` for a message, unprintable
/// ones made visible, `…` when cut: enough to recognise a value, too
/// little to flood a terminal or leak a file through an error.
pub fn excerpt(text: &str, max_chars: usize) -> String {
    let mut out = String::new();
    for (i, c) in text.chars().enumerate() {
        if i == max_chars {
            out.push('…');
            break;
        }
        if is_unprintable(c) {
            push_visible(&mut out, c);
        } else {
            out.push(c);
        }
    }
    out
}

/// For one line on a terminal: every control character (including line
/// breaks) is shown as `\u{..}`, so no escape sequence reaches the tty.
pub fn terminal(s: &str) -> String {
    terminal_keeping(s, &[])
}

/// For multi-line terminal text (an error with its hint lines): line
/// breaks and tabs stay, every other control character is shown as `\u{..}`.
pub fn terminal_lines(s: &str) -> String {
    terminal_keeping(s, &['\n', '\t'])
}

fn terminal_keeping(s: &str, keep: &[char]) -> String {
    let hidden = |c: char| is_unprintable(c) && !keep.contains(&c);
    if !s.chars().any(hidden) {
        return s.to_owned();
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if hidden(c) {
            push_visible(&mut out, c);
        } else {
            out.push(c);
        }
    }
    out
}

/// Inline Markdown text (a list item or a table cell): HTML is inert
/// (`<`, `>`, `&` as entities), `*` emphasis, links, code spans and table
/// pipes are backslash-escaped, line breaks become spaces and other
/// control characters are shown as `\u{..}`. `_` stays: CommonMark does
/// not emphasise inside words, and snake_case keys stay readable.
pub fn markdown(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '\\' | '`' | '*' | '[' | ']' | '|' => {
                out.push('\\');
                out.push(c);
            }
            '\n' | '\r' | '\t' => out.push(' '),
            c if is_control(c) => push_visible(&mut out, c),
            c => out.push(c),
        }
    }
    out
}

/// Text for a drawn label (plot titles): control characters, which no
/// font draws and XML 1.0 forbids, become U+FFFD. Markup escaping of
/// `<`, `&`, ... is the SVG writer's job (plotters does it).
pub fn label(s: &str) -> String {
    s.chars().map(|c| if is_control(c) { '\u{fffd}' } else { c }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn terminal_shows_escape_sequences_instead_of_sending_them() {
        assert_eq!(terminal("a\u{1b}]0;x\u{7}b\u{9b}c\nd"), "a\\u{1b}]0;x\\u{7}b\\u{9b}c\\nd");
        assert_eq!(terminal_lines("line\u{1b}[2J\n  hint\tx\u{0}"), "line\\u{1b}[2J\n  hint\tx\\0");
        assert_eq!(terminal("plain — ünïcode"), "plain — ünïcode");
    }

    #[test]
    fn markdown_makes_html_and_syntax_inert() {
        assert_eq!(markdown("<script>alert(1)</script>"), "&lt;script&gt;alert(1)&lt;/script&gt;");
        assert_eq!(markdown("a|b `c` **d** [e](f) x_y\nz"), "a\\|b \\`c\\` \\*\\*d\\*\\* \\[e\\](f) x_y z");
        assert_eq!(markdown("AT&T \u{1b}"), "AT&amp;T \\u{1b}");
    }

    #[test]
    fn labels_lose_control_characters() {
        assert_eq!(label("a\u{0}b\u{1b}c"), "a\u{fffd}b\u{fffd}c");
        assert_eq!(first_control("ok\tno\u{7f}", &['\t']), Some((5, '\u{7f}')));
    }
}
