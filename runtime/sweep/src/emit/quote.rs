//! Text that stands for a value exactly, in the two languages the
//! emitters write: bash words and YAML double-quoted scalars. Paths come
//! from users and may hold spaces, quotes, `$`, newlines or anything else
//! a file name can; none of it may change what the generated file does.

/// A bash word whose value is exactly `text`, whatever it holds.
///
/// Plain when every character is inert in bash (no quoting noise for
/// `/opt/vehron/bin/vehron`); otherwise single-quoted, where nothing is
/// special but the quote itself; and when `text` holds a control
/// character (a newline, say), ANSI-C quoted (`$'…'`), so that no raw line
/// break ever reaches the file: the emitted job scripts travel in
/// here-documents, and a raw line break could end one early.
pub fn shell_word(text: &str) -> String {
    let inert = |c: char| c.is_ascii_alphanumeric() || "_./:=@%+,-".contains(c);
    if !text.is_empty() && text.chars().all(inert) {
        return text.to_owned();
    }
    if !text.chars().any(char::is_control) {
        return format!("'{}'", text.replace('\'', r"'\''"));
    }
    let mut word = String::from("$'");
    for c in text.chars() {
        match c {
            '\\' => word.push_str(r"\\"),
            '\'' => word.push_str(r"\'"),
            '\n' => word.push_str(r"\n"),
            '\t' => word.push_str(r"\t"),
            // Byte by byte (C1 controls are two bytes in UTF-8), whatever
            // the locale, and two hex digits always, so a following digit
            // is never read as part of the escape.
            c if c.is_control() => c.encode_utf8(&mut [0; 4]).bytes().for_each(|b| word.push_str(&format!("\\x{b:02x}"))),
            c => word.push(c),
        }
    }
    word.push('\'');
    word
}

/// A YAML double-quoted scalar whose value is exactly `text`: every
/// string in a manifest is written this way, so no value can read as a
/// number, a boolean, a comment or another key.
pub fn yaml_string(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            // YAML folds or refuses these inside scalars: escape them.
            c if c.is_control() || matches!(c, '\u{2028}' | '\u{2029}' | '\u{feff}') => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A literal for a Kubernetes `command`/`args` entry: the kubelet expands
/// `$(NAME)` from the container's environment there, and `$$` stands for
/// one `$`, so a path holding `$(…)` must have its `$` doubled.
pub fn kubelet_literal(text: &str) -> String {
    text.replace('$', "$$")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inert_words_stay_plain_and_others_are_quoted() {
        assert_eq!(shell_word("/opt/vehron/bin/vehron"), "/opt/vehron/bin/vehron");
        assert_eq!(shell_word("--time=01:00:00"), "--time=01:00:00");
        assert_eq!(shell_word(""), "''");
        assert_eq!(shell_word("a b"), "'a b'");
        assert_eq!(shell_word("it's $HOME"), r"'it'\''s $HOME'");
        assert_eq!(shell_word("~/x"), "'~/x'");
        assert_eq!(shell_word("*.yaml"), "'*.yaml'");
        assert_eq!(shell_word("line\nJOB\n"), r"$'line\nJOB\n'");
        assert_eq!(shell_word("a'\\\u{1}7"), r"$'a\'\\\x017'");
    }

    #[test]
    fn yaml_strings_escape_what_yaml_would_read() {
        assert_eq!(yaml_string("/data/x.yaml"), r#""/data/x.yaml""#);
        assert_eq!(yaml_string("a \"b\" \\ # c: d"), r#""a \"b\" \\ # c: d""#);
        assert_eq!(yaml_string("x\ny\u{7}"), r#""x\ny\u0007""#);
        assert_eq!(kubelet_literal("/data/$(HOME)/$x"), "/data/$$(HOME)/$$x");
    }
}
