//! The rules for text fields (names, labels, descriptions, paths): their
//! limits and the characters they refuse. Used by [`crate::schema`]'s
//! string checks; a wrong value is quoted back with [`crate::diag::excerpt`].

/// Longest name or label, in characters: room for a readable title; a
/// folder name derived from it is bounded separately.
pub const MAX_NAME_CHARS: usize = 120;
/// Longest description, in characters.
pub const MAX_TEXT_CHARS: usize = 4000;
/// Longest referenced path, in characters (PATH_MAX on Linux is 4096 bytes).
pub const MAX_PATH_CHARS: usize = 1024;

/// JSON Schema pattern: no C0, DEL or C1 control character.
pub(crate) const NO_CONTROL_PATTERN: &str = "^[^\\u0000-\\u001f\\u007f-\\u009f]*$";

/// Length and control-character rule of a text field; `Err` says what was
/// found without repeating a long or hostile value.
pub(crate) fn check_text(s: &str, non_empty: bool, max_chars: usize, allowed: &[char]) -> Result<(), String> {
    if non_empty && s.trim().is_empty() {
        return Err(if s.is_empty() { "an empty text".into() } else { "only white space".into() });
    }
    let chars = s.chars().count();
    if chars > max_chars {
        return Err(format!("{chars} characters"));
    }
    if let Some((i, c)) = vehron_core::text::first_control(s, allowed) {
        return Err(format!("the control character U+{:04X} at character {}", u32::from(c), i + 1));
    }
    Ok(())
}
