//! A small, bounded YAML document tree with source positions.
//!
//! We build our own tree from `saphyr-parser` events instead of using a
//! serde deserialiser so that (a) every node keeps its line and column for
//! error messages, (b) all problems in a file can be collected rather than
//! stopping at the first, and (c) the hostile-input limits are ours:
//! duplicate keys are refused, alias expansion has a node budget, nesting
//! has a depth limit, and documents have a size limit. Scalars follow the
//! YAML 1.2 core schema strictly: only `true`/`false` are booleans (no
//! `yes`/`on`), and quoted scalars are always strings.

use saphyr_parser::{Event, Parser, ScalarStyle, Span};
use std::collections::HashMap;

/// Hard limits for untrusted documents.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    pub max_bytes: usize,
    pub max_depth: usize,
    /// Nodes in the expanded tree, aliases included.
    pub max_nodes: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Self { max_bytes: crate::bounded::MAX_YAML_BYTES as usize, max_depth: 64, max_nodes: 200_000 }
    }
}

/// 1-based line and column of a node's first character.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Pos {
    pub line: u32,
    pub col: u32,
}

impl Pos {
    fn of(span: &Span) -> Self {
        Self { line: span.start.line() as u32, col: span.start.col() as u32 + 1 }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Null,
    Bool(bool),
    Number(f64),
    /// `quoted` remembers whether the text was quoted, for hints.
    Str {
        text: String,
        quoted: bool,
    },
    Seq(Vec<Node>),
    Map(Vec<(Key, Node)>),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Key {
    pub name: String,
    pub pos: Pos,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    pub value: Value,
    pub pos: Pos,
}

impl Node {
    pub fn type_name(&self) -> &'static str {
        match &self.value {
            Value::Null => "null",
            Value::Bool(_) => "a boolean",
            Value::Number(_) => "a number",
            Value::Str { .. } => "a string",
            Value::Seq(_) => "a list",
            Value::Map(_) => "a mapping",
        }
    }

    fn size(&self) -> usize {
        1 + match &self.value {
            Value::Seq(items) => items.iter().map(Node::size).sum(),
            Value::Map(entries) => entries.iter().map(|(_, v)| 1 + v.size()).sum(),
            _ => 0,
        }
    }
}

/// Why a document could not be turned into a tree.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntaxError {
    pub pos: Pos,
    pub message: String,
    pub hint: Option<String>,
}

enum Open {
    Seq { items: Vec<Node>, pos: Pos, anchor: usize },
    Map { entries: Vec<(Key, Node)>, pending: Option<Key>, pos: Pos, anchor: usize },
}

/// Parses one YAML document. An empty document is `Null`.
pub fn parse(text: &str, limits: Limits) -> Result<Node, SyntaxError> {
    if text.len() > limits.max_bytes {
        return Err(SyntaxError {
            pos: Pos { line: 1, col: 1 },
            message: format!("file is {} bytes; configuration files are limited to {} bytes", text.len(), limits.max_bytes),
            hint: Some("a vehicle or testcase file is a few kilobytes; is this the right file?".into()),
        });
    }
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    Builder { limits, stack: Vec::new(), anchors: HashMap::new(), nodes: 0, root: None, docs: 0 }.run(text)
}

struct Builder {
    limits: Limits,
    stack: Vec<Open>,
    anchors: HashMap<usize, Node>,
    nodes: usize,
    root: Option<Node>,
    docs: u32,
}

impl Builder {
    fn run(mut self, text: &str) -> Result<Node, SyntaxError> {
        for item in Parser::new_from_str(text) {
            let (event, span) = item.map_err(|e| scan_error(text, &e))?;
            let pos = Pos::of(&span);
            match event {
                Event::DocumentStart(_) => {
                    self.docs += 1;
                    if self.docs > 1 {
                        return Err(SyntaxError {
                            pos,
                            message: "more than one YAML document in the file".into(),
                            hint: Some("remove the second `---` section; one file holds one vehicle or one testcase".into()),
                        });
                    }
                }
                Event::Scalar(text, style, anchor, tag) => {
                    if let Some(tag) = tag {
                        return Err(SyntaxError {
                            pos,
                            message: format!("YAML tags are not supported (found `{}`)", crate::diag::excerpt(&format!("{}{}", tag.handle, tag.suffix))),
                            hint: Some("write the plain value without a `!` tag".into()),
                        });
                    }
                    let value = scalar_value(&text, style);
                    self.emit(Node { value, pos }, anchor)?;
                }
                Event::SequenceStart(anchor, _) => {
                    self.open(Open::Seq { items: Vec::new(), pos, anchor }, pos)?;
                }
                Event::MappingStart(anchor, _) => {
                    self.open(Open::Map { entries: Vec::new(), pending: None, pos, anchor }, pos)?;
                }
                Event::SequenceEnd | Event::MappingEnd => {
                    let (node, anchor) = match self.stack.pop() {
                        Some(Open::Seq { items, pos, anchor }) => (Node { value: Value::Seq(items), pos }, anchor),
                        Some(Open::Map { entries, pos, anchor, .. }) => (Node { value: Value::Map(entries), pos }, anchor),
                        None => unreachable!("parser emitted an unbalanced end event"),
                    };
                    self.nodes -= 1; // counted when opened
                    self.emit(node, anchor)?;
                }
                Event::Alias(id) => {
                    let node = self.anchors.get(&id).cloned().ok_or_else(|| SyntaxError { pos, message: "alias refers to an unknown anchor".into(), hint: None })?;
                    let size = node.size();
                    if self.nodes + size > self.limits.max_nodes {
                        return Err(budget_error(pos, self.limits));
                    }
                    // emit() counts the node itself once more
                    self.nodes += size - 1;
                    self.emit(Node { pos, ..node }, 0)?;
                }
                Event::StreamStart | Event::StreamEnd | Event::DocumentEnd | Event::Nothing => {}
            }
        }
        Ok(self.root.unwrap_or(Node { value: Value::Null, pos: Pos { line: 1, col: 1 } }))
    }

    fn open(&mut self, open: Open, pos: Pos) -> Result<(), SyntaxError> {
        if self.stack.len() >= self.limits.max_depth {
            return Err(SyntaxError {
                pos,
                message: format!("nesting deeper than {} levels", self.limits.max_depth),
                hint: Some("configuration files are a few levels deep; check for runaway brackets".into()),
            });
        }
        self.count(pos)?;
        self.stack.push(open);
        Ok(())
    }

    fn count(&mut self, pos: Pos) -> Result<(), SyntaxError> {
        self.nodes += 1;
        if self.nodes > self.limits.max_nodes {
            return Err(budget_error(pos, self.limits));
        }
        Ok(())
    }

    fn emit(&mut self, node: Node, anchor: usize) -> Result<(), SyntaxError> {
        self.count(node.pos)?;
        if anchor != 0 {
            self.anchors.insert(anchor, node.clone());
        }
        match self.stack.last_mut() {
            None => self.root = Some(node),
            Some(Open::Seq { items, .. }) => items.push(node),
            Some(Open::Map { entries, pending, .. }) => match pending.take() {
                None => {
                    let name = match node.value {
                        Value::Str { text, .. } => text,
                        Value::Number(_) | Value::Bool(_) | Value::Null => scalar_key_text(&node),
                        _ => return Err(SyntaxError { pos: node.pos, message: "a mapping key must be a plain name".into(), hint: None }),
                    };
                    if let Some((first, _)) = entries.iter().find(|(k, _)| k.name == name) {
                        return Err(SyntaxError {
                            pos: node.pos,
                            message: format!("duplicate key `{}` (first given at line {})", crate::diag::excerpt(&name), first.pos.line),
                            hint: Some("keep one of the two entries; YAML does not allow repeated keys".into()),
                        });
                    }
                    *pending = Some(Key { name, pos: node.pos });
                }
                Some(key) => entries.push((key, node)),
            },
        }
        Ok(())
    }
}

fn budget_error(pos: Pos, limits: Limits) -> SyntaxError {
    SyntaxError {
        pos,
        message: format!("document expands to more than {} nodes (alias expansion?)", limits.max_nodes),
        hint: Some("anchors and aliases that multiply each other are refused; write the values out".into()),
    }
}

fn scalar_key_text(node: &Node) -> String {
    match &node.value {
        Value::Number(x) => format!("{x}"),
        Value::Bool(b) => b.to_string(),
        _ => "null".into(),
    }
}

fn scalar_value(text: &str, style: ScalarStyle) -> Value {
    if style != ScalarStyle::Plain {
        return Value::Str { text: text.to_owned(), quoted: true };
    }
    match text {
        "" | "~" | "null" | "Null" | "NULL" => return Value::Null,
        "true" | "True" | "TRUE" => return Value::Bool(true),
        "false" | "False" | "FALSE" => return Value::Bool(false),
        _ => {}
    }
    if let Some(x) = parse_number(text) {
        return Value::Number(x);
    }
    Value::Str { text: text.to_owned(), quoted: false }
}

/// YAML 1.2 core-schema numbers: decimal, `0x`/`0o` integers, `.inf`,
/// `.nan`. Anything else (`1_000`, `1,5`) stays a string and is reported
/// by the reader with a hint.
fn parse_number(t: &str) -> Option<f64> {
    match t {
        ".inf" | ".Inf" | ".INF" | "+.inf" | "+.Inf" | "+.INF" => return Some(f64::INFINITY),
        "-.inf" | "-.Inf" | "-.INF" => return Some(f64::NEG_INFINITY),
        ".nan" | ".NaN" | ".NAN" => return Some(f64::NAN),
        _ => {}
    }
    if let Some(hex) = t.strip_prefix("0x") {
        return i64::from_str_radix(hex, 16).ok().map(|v| v as f64);
    }
    if let Some(oct) = t.strip_prefix("0o") {
        return i64::from_str_radix(oct, 8).ok().map(|v| v as f64);
    }
    let body = t.strip_prefix(['-', '+']).unwrap_or(t);
    let first = body.chars().next()?;
    if !(first.is_ascii_digit() || first == '.') {
        return None; // rejects "inf", "nan", "infinity" spelled the Rust way
    }
    if !body.chars().all(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '-' | '+')) {
        return None;
    }
    t.parse::<f64>().ok()
}

fn scan_error(text: &str, e: &saphyr_parser::ScanError) -> SyntaxError {
    let m = e.marker();
    let line_no = m.line().max(1);
    let line_text = text.lines().nth(line_no - 1).unwrap_or("");
    let hint = if let Some(at) = crate::diag::nul_position(text) {
        // saphyr reads NUL as the end of input; name the byte, not a tab.
        Some(format!("the file contains a NUL byte (\\0) at line {}, column {}; YAML files are plain text: is this the right file?", at.line, at.col))
    } else if line_text.contains('\t') || e.info().contains("tab") {
        Some("YAML indentation must use spaces; this line contains a tab".into())
    } else if e.info().contains("recursion limit") {
        return SyntaxError {
            pos: Pos { line: line_no as u32, col: m.col() as u32 + 1 },
            message: "nesting is too deep for a configuration file".into(),
            hint: Some("configuration files are a few levels deep; check for runaway brackets".into()),
        };
    } else if e.info().contains("mapping values are not allowed") {
        Some("a value contains `: `; quote it, or check the indentation of the line above".into())
    } else {
        None
    };
    SyntaxError { pos: Pos { line: line_no as u32, col: m.col() as u32 + 1 }, message: format!("YAML syntax error: {}", e.info()), hint }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: &str) -> Result<Node, SyntaxError> {
        parse(s, Limits::default())
    }

    #[test]
    fn scalars_follow_the_core_schema_strictly() {
        let n = p("a: yes\nb: true\nc: '1.5'\nd: 1.5\ne: ~\nf: 1e3\n").unwrap();
        let Value::Map(m) = n.value else { panic!() };
        assert_eq!(m[0].1.value, Value::Str { text: "yes".into(), quoted: false });
        assert_eq!(m[1].1.value, Value::Bool(true));
        assert_eq!(m[2].1.value, Value::Str { text: "1.5".into(), quoted: true });
        assert_eq!(m[3].1.value, Value::Number(1.5));
        assert_eq!(m[4].1.value, Value::Null);
        assert_eq!(m[5].1.value, Value::Number(1000.0));
        assert_eq!(m[3].1.pos, Pos { line: 4, col: 4 });
    }

    #[test]
    fn duplicate_keys_are_refused_with_both_lines() {
        let e = p("vehicle:\n  mass_kg: 1\n  mass_kg: 2\n").unwrap_err();
        assert!(e.message.contains("duplicate key `mass_kg` (first given at line 2)"), "{e:?}");
        assert_eq!(e.pos.line, 3);
    }

    #[test]
    fn alias_bombs_hit_the_node_budget() {
        let mut s = String::from("a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n");
        for i in 1..10 {
            let prev = i - 1;
            s.push_str(&format!("a{i}: &a{i} [*a{prev}, *a{prev}, *a{prev}, *a{prev}, *a{prev}, *a{prev}, *a{prev}, *a{prev}, *a{prev}, *a{prev}]\n"));
        }
        let e = p(&s).unwrap_err();
        assert!(e.message.contains("expands to more than"), "{e:?}");
    }

    #[test]
    fn deep_nesting_is_refused_without_overflowing_the_stack() {
        let s = "[".repeat(10_000) + &"]".repeat(10_000);
        let e = p(&s).unwrap_err();
        assert!(e.message.contains("nesting"), "{e:?}");
        let s = "a:\n".to_string() + &(1..80).map(|i| format!("{}b{i}:\n", " ".repeat(2 * i))).collect::<String>();
        let e = p(&s).unwrap_err();
        assert!(e.message.contains("nesting deeper than 64"), "{e:?}");
    }

    #[test]
    fn tabs_get_a_hint() {
        let e = p("vehicle:\n\tmass_kg: 1\n").unwrap_err();
        assert_eq!(e.pos.line, 2);
        assert!(e.hint.unwrap().contains("tab"));
    }

    #[test]
    fn a_nul_byte_is_named_not_taken_for_a_tab() {
        let e = p("vehicle:\n  name: a\0b\n\tx: 1\n").unwrap_err();
        let hint = e.hint.unwrap();
        assert!(hint.contains("NUL byte (\\0) at line 2, column 10"), "{hint}");
        assert!(!hint.contains("tab"), "{hint}");
    }

    #[test]
    fn empty_and_bom_documents() {
        assert_eq!(p("").unwrap().value, Value::Null);
        assert!(matches!(p("\u{feff}a: 1\n").unwrap().value, Value::Map(_)));
    }

    #[test]
    fn oversized_documents_are_refused_before_parsing() {
        let e = parse("a: 1\n", Limits { max_bytes: 2, ..Limits::default() }).unwrap_err();
        assert!(e.message.contains("limited to 2 bytes"));
    }
}
