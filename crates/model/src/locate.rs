//! Where things are in a RON text.
//!
//! serde gives values without positions, so validation errors (an unknown
//! body name, a negative mass) would have nowhere to point. This module reads
//! the same text a second time into a tree of spans, and a validation error
//! names the value it is about by a [`Path`] (`bodies[2].mass`) that the tree
//! turns into a byte range. It only runs on text that `ron` has already
//! parsed, so it can be lenient; where a path cannot be followed to the end
//! (a field left at its default is not in the text), the deepest node found
//! stands in: the error then points at the enclosing struct.

use std::ops::Range;

/// One step of a path into a RON value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Seg {
    /// A named field of a struct, struct variant or anonymous struct.
    Field(&'static str),
    /// The n-th element of a list or tuple (also a newtype's content: index 0).
    Index(usize),
    /// The key of the n-th entry of a map.
    Key(usize),
    /// The value of the n-th entry of a map.
    Value(usize),
}

/// A path from the root value of a file to one of its parts.
pub(crate) type Path = Vec<Seg>;

#[derive(Debug)]
struct Node {
    span: Range<usize>,
    kind: Kind,
}

#[derive(Debug)]
enum Kind {
    Atom,
    Struct(Vec<(String, Node)>),
    Seq(Vec<Node>),
    Map(Vec<(Node, Node)>),
}

/// The span tree of one RON text.
#[derive(Debug)]
pub(crate) struct SpanTree {
    root: Option<Node>,
    len: usize,
}

impl SpanTree {
    pub(crate) fn new(text: &str) -> Self {
        let mut parser = Parser { text: text.as_bytes(), pos: 0 };
        parser.skip_trivia();
        let root = parser.value();
        SpanTree { root, len: text.len() }
    }

    /// The byte range of the value at `path`, or of its deepest ancestor
    /// present in the text.
    pub(crate) fn span(&self, path: &[Seg]) -> Range<usize> {
        let Some(mut node) = self.root.as_ref() else {
            return 0..self.len.min(1);
        };
        let mut span = node.span.clone();
        for seg in path {
            let next = match (&node.kind, seg) {
                (Kind::Struct(fields), Seg::Field(name)) => {
                    fields.iter().find(|(key, _)| key == name).map(|(_, value)| value)
                }
                (Kind::Seq(items), Seg::Index(index)) => items.get(*index),
                (Kind::Map(entries), Seg::Key(index)) => entries.get(*index).map(|(key, _)| key),
                (Kind::Map(entries), Seg::Value(index)) => entries.get(*index).map(|(_, value)| value),
                _ => None,
            };
            match next {
                Some(child) => {
                    node = child;
                    span = child.span.clone();
                }
                None => break,
            }
        }
        span
    }
}

/// The bytes of the struct field whose name starts at byte `start`: the
/// name, its `:`, its value and a comma after it, or `None` if no whole
/// field starts there. Blanking them leaves a text in which the field was
/// never written, so a parser can go on to the next problem.
pub(crate) fn field_extent(text: &str, start: usize) -> Option<Range<usize>> {
    let mut parser = Parser { text: text.as_bytes(), pos: start };
    while parser.peek().is_some_and(|c| c.is_ascii_alphanumeric() || c == b'_') {
        parser.pos += 1;
    }
    if parser.pos == start {
        return None;
    }
    parser.skip_trivia();
    if parser.peek()? != b':' {
        return None;
    }
    parser.pos += 1;
    parser.skip_trivia();
    parser.value()?;
    let end = parser.pos;
    parser.skip_trivia();
    Some(start..if parser.peek() == Some(b',') { parser.pos + 1 } else { end })
}

struct Parser<'a> {
    text: &'a [u8],
    pos: usize,
}

impl Parser<'_> {
    fn peek(&self) -> Option<u8> {
        self.text.get(self.pos).copied()
    }

    fn peek_at(&self, offset: usize) -> Option<u8> {
        self.text.get(self.pos + offset).copied()
    }

    /// Skips whitespace, comments and `#![enable(…)]` attributes.
    fn skip_trivia(&mut self) {
        loop {
            match (self.peek(), self.peek_at(1)) {
                (Some(c), _) if c.is_ascii_whitespace() => self.pos += 1,
                (Some(b'/'), Some(b'/')) => {
                    while let Some(c) = self.peek() {
                        if c == b'\n' {
                            break;
                        }
                        self.pos += 1;
                    }
                }
                (Some(b'/'), Some(b'*')) => {
                    // RON block comments nest.
                    let mut depth = 0usize;
                    while self.pos < self.text.len() {
                        match (self.peek(), self.peek_at(1)) {
                            (Some(b'/'), Some(b'*')) => {
                                depth += 1;
                                self.pos += 2;
                            }
                            (Some(b'*'), Some(b'/')) => {
                                depth -= 1;
                                self.pos += 2;
                                if depth == 0 {
                                    break;
                                }
                            }
                            _ => self.pos += 1,
                        }
                    }
                }
                (Some(b'#'), _) => {
                    while let Some(c) = self.peek() {
                        self.pos += 1;
                        if c == b']' {
                            break;
                        }
                    }
                }
                _ => return,
            }
        }
    }

    fn is_atom_byte(c: u8) -> bool {
        !(c.is_ascii_whitespace()
            || matches!(c, b'(' | b')' | b'[' | b']' | b'{' | b'}' | b',' | b':' | b'"' | b'\''))
    }

    fn value(&mut self) -> Option<Node> {
        let start = self.pos;
        match self.peek()? {
            b'(' => self.parenthesised(start),
            b'[' => {
                self.pos += 1;
                let items = self.items(b']')?;
                Some(Node { span: start..self.pos, kind: Kind::Seq(items) })
            }
            b'{' => self.map(start),
            b'"' => {
                self.string();
                Some(Node { span: start..self.pos, kind: Kind::Atom })
            }
            b'\'' => {
                self.pos += 1;
                while let Some(c) = self.peek() {
                    self.pos += 1;
                    match c {
                        b'\\' => self.pos += 1,
                        b'\'' => break,
                        _ => {}
                    }
                }
                Some(Node { span: start..self.pos, kind: Kind::Atom })
            }
            b'r' if matches!(self.peek_at(1), Some(b'"' | b'#')) => {
                self.raw_string();
                Some(Node { span: start..self.pos, kind: Kind::Atom })
            }
            b'b' if self.peek_at(1) == Some(b'"') => {
                self.pos += 1;
                self.string();
                Some(Node { span: start..self.pos, kind: Kind::Atom })
            }
            c if Self::is_atom_byte(c) => {
                while self.peek().is_some_and(Self::is_atom_byte) {
                    self.pos += 1;
                }
                let end = self.pos;
                let before_trivia = self.pos;
                self.skip_trivia();
                if self.peek() == Some(b'(') {
                    // A named struct, tuple struct or enum variant: the span
                    // covers the name too.
                    self.parenthesised(start)
                } else {
                    self.pos = before_trivia;
                    Some(Node { span: start..end, kind: Kind::Atom })
                }
            }
            _ => None,
        }
    }

    fn string(&mut self) {
        self.pos += 1;
        while let Some(c) = self.peek() {
            self.pos += 1;
            match c {
                b'\\' => self.pos += 1,
                b'"' => break,
                _ => {}
            }
        }
    }

    fn raw_string(&mut self) {
        self.pos += 1;
        let mut hashes = 0;
        while self.peek() == Some(b'#') {
            hashes += 1;
            self.pos += 1;
        }
        self.pos += 1; // the opening quote
        while self.pos < self.text.len() {
            if self.peek() == Some(b'"') && (1..=hashes).all(|offset| self.peek_at(offset) == Some(b'#')) {
                self.pos += 1 + hashes;
                return;
            }
            self.pos += 1;
        }
    }

    /// Content of `( … )`, the cursor on the `(`: fields if it opens with
    /// `identifier:`, else a tuple.
    fn parenthesised(&mut self, start: usize) -> Option<Node> {
        self.pos += 1;
        self.skip_trivia();
        let checkpoint = self.pos;
        let mut is_struct = false;
        if self.peek().is_some_and(|c| c.is_ascii_alphabetic() || c == b'_') {
            while self.peek().is_some_and(|c| c.is_ascii_alphanumeric() || c == b'_') {
                self.pos += 1;
            }
            self.skip_trivia();
            is_struct = self.peek() == Some(b':');
        }
        self.pos = checkpoint;
        if !is_struct {
            let items = self.items(b')')?;
            return Some(Node { span: start..self.pos, kind: Kind::Seq(items) });
        }
        let fields = self.entries(b')', |parser| {
            let key_start = parser.pos;
            while parser.peek().is_some_and(|c| c.is_ascii_alphanumeric() || c == b'_') {
                parser.pos += 1;
            }
            Some(String::from_utf8_lossy(&parser.text[key_start..parser.pos]).into_owned())
        })?;
        Some(Node { span: start..self.pos, kind: Kind::Struct(fields) })
    }

    /// Comma-separated values up to `close`, the cursor after the opener.
    fn items(&mut self, close: u8) -> Option<Vec<Node>> {
        let mut items = Vec::new();
        loop {
            self.skip_trivia();
            match self.peek()? {
                c if c == close => {
                    self.pos += 1;
                    return Some(items);
                }
                b',' => self.pos += 1,
                _ => items.push(self.value()?),
            }
        }
    }

    fn map(&mut self, start: usize) -> Option<Node> {
        self.pos += 1;
        let entries = self.entries(b'}', Self::value)?;
        Some(Node { span: start..self.pos, kind: Kind::Map(entries) })
    }

    /// Comma-separated `key: value` entries up to `close`, the cursor after
    /// the opener; `key` reads one key.
    fn entries<K>(
        &mut self,
        close: u8,
        mut key: impl FnMut(&mut Self) -> Option<K>,
    ) -> Option<Vec<(K, Node)>> {
        let mut entries = Vec::new();
        loop {
            self.skip_trivia();
            match self.peek()? {
                c if c == close => {
                    self.pos += 1;
                    return Some(entries);
                }
                b',' => self.pos += 1,
                _ => {
                    let key = key(self)?;
                    self.skip_trivia();
                    if self.peek()? != b':' {
                        return None;
                    }
                    self.pos += 1;
                    self.skip_trivia();
                    let value = self.value()?;
                    entries.push((key, value));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text_at<'a>(text: &'a str, path: &[Seg]) -> &'a str {
        &text[SpanTree::new(text).span(path)]
    }

    #[test]
    fn follows_fields_lists_maps_and_variants() {
        let text = r#"#![enable(implicit_some)]
// a comment with ( and "
Model( /* nested /* block */ comment */
    name: "x",
    parameters: { "k": 1.0, "m": -2e3 },
    bodies: [ Body(name: "a", mass: 3), Body(name: "b", mass: "m", at: (1.0, -2.5)) ],
    links: [ Link(lower: Rail(Left)), Link(lower: Body("a")) ],
)"#;
        assert_eq!(text_at(text, &[Seg::Field("name")]), "\"x\"");
        assert_eq!(text_at(text, &[Seg::Field("parameters"), Seg::Key(1)]), "\"m\"");
        assert_eq!(text_at(text, &[Seg::Field("parameters"), Seg::Value(1)]), "-2e3");
        assert_eq!(text_at(text, &[Seg::Field("bodies"), Seg::Index(1), Seg::Field("mass")]), "\"m\"");
        assert_eq!(
            text_at(text, &[Seg::Field("bodies"), Seg::Index(1), Seg::Field("at"), Seg::Index(1)]),
            "-2.5"
        );
        assert_eq!(text_at(text, &[Seg::Field("links"), Seg::Index(1), Seg::Field("lower")]), "Body(\"a\")");
        assert_eq!(
            text_at(text, &[Seg::Field("links"), Seg::Index(0), Seg::Field("lower"), Seg::Index(0)]),
            "Left"
        );
    }

    #[test]
    fn a_field_extent_covers_name_value_and_comma() {
        let text = "Load(naem: \"a\", mass: Value(( 1, 2 )) /* c */ , size: (1, 2, 3))";
        let at = |name: &str| {
            field_extent(text, text.find(name).expect("the name is in the text")).map(|span| &text[span])
        };
        assert_eq!(at("naem"), Some("naem: \"a\","));
        assert_eq!(at("mass"), Some("mass: Value(( 1, 2 )) /* c */ ,"));
        assert_eq!(at("size"), Some("size: (1, 2, 3)"));
        assert_eq!(field_extent(text, 0), None, "`Load(` is not a field");
    }

    #[test]
    fn a_missing_field_falls_back_to_its_struct() {
        let text = "Model(bodies: [Body(name: \"a\")])";
        assert_eq!(
            text_at(text, &[Seg::Field("bodies"), Seg::Index(0), Seg::Field("inertia")]),
            "Body(name: \"a\")"
        );
    }

    #[test]
    fn unparseable_text_still_gives_a_span() {
        let tree = SpanTree::new("Model(name: ");
        assert_eq!(tree.span(&[Seg::Field("name")]), 0..1);
    }
}
