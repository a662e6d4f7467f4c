//! A located view of one XML element: property lookups with OpenSim's defaults and errors that
//! carry the file, line:column and element path.

use std::cell::RefCell;
use std::collections::HashSet;

use crate::error::{ErrorKind, OsimError};
use crate::xml::Element;

/// The set of elements the reader has looked at (by address), shared by all nodes of one read;
/// used to warn about property elements nobody reads (typos).
pub(crate) type Seen = RefCell<HashSet<usize>>;

/// One element plus where it is (file and element path), for located errors.
#[derive(Clone)]
pub(crate) struct Node<'a> {
    pub el: &'a Element,
    pub file: &'a str,
    pub path: String,
    seen: &'a Seen,
}

pub(crate) type Res<T> = Result<T, OsimError>;

/// Parses an OpenSim double: Rust's correctly rounded parse plus `Inf`/`-Inf`/`NaN` spellings
/// (case-insensitive, optional sign).
pub(crate) fn parse_f64(s: &str) -> Option<f64> {
    let t = s.trim();
    if let Ok(v) = t.parse::<f64>() {
        return Some(v);
    }
    let (neg, body) = match t.strip_prefix('-') {
        Some(b) => (true, b),
        None => (false, t.strip_prefix('+').unwrap_or(t)),
    };
    let v = match body.to_ascii_lowercase().as_str() {
        "inf" | "infinity" | "1.#inf" => f64::INFINITY,
        "nan" | "1.#ind" | "1.#qnan" | "nan(ind)" => f64::NAN,
        _ => return None,
    };
    Some(if neg { -v } else { v })
}

impl<'a> Node<'a> {
    /// The root node of a document.
    pub fn root(el: &'a Element, file: &'a str, path: &str, seen: &'a Seen) -> Self {
        Node {
            el,
            file,
            path: path.to_string(),
            seen,
        }
    }

    /// Records that this element was read.
    pub fn mark(&self) {
        self.seen
            .borrow_mut()
            .insert(self.el as *const Element as usize);
    }

    /// Whether this element was read (see [`Node::mark`]).
    pub fn is_seen(&self) -> bool {
        self.seen
            .borrow()
            .contains(&(self.el as *const Element as usize))
    }

    /// A node for a child element `el` of this one.
    pub fn sub(&self, el: &'a Element) -> Node<'a> {
        // Sets have fixed names (`forceset`, ...): leave them out, as in
        // `Model/ForceSet/objects/Millard2012EquilibriumMuscle[FDS2]/max_isometric_force`.
        let seg = match el.attr("name") {
            Some(n) if !n.is_empty() && !el.name.ends_with("Set") => format!("{}[{}]", el.name, n),
            _ => el.name.clone(),
        };
        Node {
            el,
            file: self.file,
            path: format!("{}/{}", self.path, seg),
            seen: self.seen,
        }
    }

    /// The first child with tag `tag` (marked as read).
    pub fn child(&self, tag: &str) -> Option<Node<'a>> {
        let c = self.el.child(tag).map(|c| self.sub(c));
        if let Some(c) = &c {
            c.mark();
        }
        c
    }

    /// All child elements.
    pub fn children(&self) -> impl Iterator<Item = Node<'a>> + '_ {
        self.el.children.iter().map(move |c| self.sub(c))
    }

    /// The element's tag.
    pub fn tag(&self) -> &'a str {
        &self.el.name
    }

    /// The `name` attribute (or `""`).
    pub fn name(&self) -> &'a str {
        self.el.name_attr()
    }

    /// Trimmed text content.
    pub fn text(&self) -> &'a str {
        self.el.text.trim()
    }

    /// An error located at this element.
    pub fn err(&self, kind: ErrorKind, message: impl Into<String>) -> OsimError {
        OsimError::new(
            kind,
            self.file,
            Some(self.el.pos),
            self.path.clone(),
            message,
        )
    }

    /// This element's text as one double.
    pub fn as_f64(&self) -> Res<f64> {
        let t = self.text();
        parse_f64(t).ok_or_else(|| {
            self.err(
                ErrorKind::Number,
                format!(
                    "expected a number (e.g. 0.5, 1e-3, Inf, NaN), found {:?}",
                    clip(t)
                ),
            )
        })
    }

    /// This element's text as whitespace-separated doubles.
    pub fn as_f64_list(&self) -> Res<Vec<f64>> {
        self.text()
            .split_whitespace()
            .map(|w| {
                parse_f64(w).ok_or_else(|| {
                    self.err(
                        ErrorKind::Number,
                        format!("expected whitespace-separated numbers, found {:?}", clip(w)),
                    )
                })
            })
            .collect()
    }

    /// This element's text as exactly `N` doubles.
    pub fn as_vec<const N: usize>(&self) -> Res<[f64; N]> {
        let v = self.as_f64_list()?;
        <[f64; N]>::try_from(v.as_slice()).map_err(|_| {
            self.err(
                ErrorKind::VectorLength,
                format!(
                    "expected {N} numbers, found {} ({:?})",
                    v.len(),
                    clip(self.text())
                ),
            )
        })
    }

    /// This element's text as a boolean (`true`/`false`, case-insensitive; OpenSim also accepts
    /// `1`/`0`).
    pub fn as_bool(&self) -> Res<bool> {
        match self.text().to_ascii_lowercase().as_str() {
            "true" | "1" => Ok(true),
            "false" | "0" => Ok(false),
            other => Err(self.err(
                ErrorKind::Boolean,
                format!("expected true or false, found {:?}", clip(other)),
            )),
        }
    }

    /// This element's text as an integer.
    pub fn as_i64(&self) -> Res<i64> {
        let t = self.text();
        t.parse::<i64>()
            .ok()
            .or_else(|| {
                // OpenSim writes some integer properties through a double formatter.
                parse_f64(t)
                    .filter(|v| v.fract() == 0.0 && v.abs() < 9.0e15)
                    .map(|v| v as i64)
            })
            .ok_or_else(|| {
                self.err(
                    ErrorKind::Number,
                    format!("expected an integer, found {:?}", clip(t)),
                )
            })
    }

    /// A property child that exists and is not empty.
    fn prop(&self, tag: &str) -> Option<Node<'a>> {
        self.child(tag).filter(|c| !c.text().is_empty())
    }

    /// Double property `tag`, `default` when absent or empty.
    pub fn f64_or(&self, tag: &str, default: f64) -> Res<f64> {
        self.prop(tag).map_or(Ok(default), |c| c.as_f64())
    }

    /// Optional double property (absent or empty ⇒ `None`).
    pub fn opt_f64(&self, tag: &str) -> Res<Option<f64>> {
        self.prop(tag).map(|c| c.as_f64()).transpose()
    }

    /// Vector property of `N` doubles, `default` when absent or empty.
    pub fn vec_or<const N: usize>(&self, tag: &str, default: [f64; N]) -> Res<[f64; N]> {
        self.prop(tag).map_or(Ok(default), |c| c.as_vec::<N>())
    }

    /// List-of-doubles property (absent ⇒ empty).
    pub fn f64_list(&self, tag: &str) -> Res<Vec<f64>> {
        self.child(tag).map_or(Ok(Vec::new()), |c| c.as_f64_list())
    }

    /// Boolean property, `default` when absent or empty.
    pub fn bool_or(&self, tag: &str, default: bool) -> Res<bool> {
        self.prop(tag).map_or(Ok(default), |c| c.as_bool())
    }

    /// String property (trimmed), if present and non-empty.
    pub fn str_prop(&self, tag: &str) -> Option<&'a str> {
        self.prop(tag).map(|c| c.text())
    }

    /// The element's position (for reports).
    pub fn pos(&self) -> crate::xml::Pos {
        self.el.pos
    }
}

/// Shortens long text for messages.
pub(crate) fn clip(s: &str) -> String {
    const MAX: usize = 60;
    if s.chars().count() <= MAX {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(MAX).collect();
        t.push('…');
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn double_spellings() {
        assert_eq!(parse_f64("Inf"), Some(f64::INFINITY));
        assert_eq!(parse_f64("-Inf"), Some(f64::NEG_INFINITY));
        assert_eq!(parse_f64(" -inf "), Some(f64::NEG_INFINITY));
        assert!(parse_f64("NaN").is_some_and(f64::is_nan));
        assert!(parse_f64("-nan").is_some_and(f64::is_nan));
        assert_eq!(parse_f64("0.20000000000000001"), Some(0.2));
        assert_eq!(parse_f64("1e-3"), Some(0.001));
        assert_eq!(parse_f64("abc"), None);
        assert_eq!(parse_f64(""), None);
    }
}
