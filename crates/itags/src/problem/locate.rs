//! Finds the line and column of a [`JsonPath`] in JSON source text, so that
//! semantic errors point into the file like syntax errors do.
//!
//! A small scanner over text that already parsed; on anything unexpected it
//! gives up and returns `None` rather than guessing.

use super::diagnostic::{JsonPath, Location, Segment};

/// The location of the value at `path` (of the key, for object members).
pub fn locate(text: &str, path: &JsonPath) -> Option<Location> {
    let mut s = Scanner {
        bytes: text.as_bytes(),
        pos: 0,
    };
    let mut at = {
        s.skip_ws();
        s.pos
    };
    for seg in &path.0 {
        s.skip_ws();
        at = match seg {
            Segment::Key(key) => s.find_member(|_, k| k == key)?,
            Segment::Member(n, _) => s.find_member(|i, _| i == *n)?,
            Segment::Index(n) => s.find_element(*n)?,
        };
    }
    Some(location_of(text, at))
}

/// Line and column (1-based, column in characters) of byte offset `at`.
pub fn location_of(text: &str, at: usize) -> Location {
    let before = &text[..at.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    Location {
        line,
        column: before[line_start..].chars().count() + 1,
    }
}

struct Scanner<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl Scanner<'_> {
    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.pos).copied()
    }

    fn skip_ws(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t' | b'\n' | b'\r')) {
            self.pos += 1;
        }
    }

    fn eat(&mut self, b: u8) -> Option<()> {
        self.skip_ws();
        (self.peek()? == b).then(|| self.pos += 1)
    }

    /// Reads a string literal and returns its decoded text.
    fn string(&mut self) -> Option<String> {
        self.skip_ws();
        let start = self.pos;
        self.eat(b'"')?;
        loop {
            match self.peek()? {
                b'"' => {
                    self.pos += 1;
                    break;
                }
                b'\\' => self.pos += 2,
                _ => self.pos += 1,
            }
        }
        let raw = std::str::from_utf8(self.bytes.get(start..self.pos)?).ok()?;
        serde_json::from_str(raw).ok()
    }

    /// Skips one value of any kind.
    fn skip_value(&mut self) -> Option<()> {
        self.skip_ws();
        match self.peek()? {
            b'"' => self.string().map(drop),
            b'{' | b'[' => {
                self.pos += 1;
                let mut depth = 1usize;
                while depth > 0 {
                    match self.peek()? {
                        b'"' => {
                            self.string()?;
                            continue;
                        }
                        b'{' | b'[' => depth += 1,
                        b'}' | b']' => depth -= 1,
                        _ => {}
                    }
                    self.pos += 1;
                }
                Some(())
            }
            _ => {
                while !matches!(self.peek(), None | Some(b',' | b'}' | b']')) {
                    self.pos += 1;
                }
                Some(())
            }
        }
    }

    /// In an object starting here, moves to the value of the first member
    /// that `want(index, key)` accepts; returns the key's offset.
    fn find_member(&mut self, want: impl Fn(usize, &str) -> bool) -> Option<usize> {
        self.eat(b'{')?;
        for i in 0.. {
            self.skip_ws();
            if self.peek()? == b'}' {
                return None;
            }
            let key_at = self.pos;
            let key = self.string()?;
            self.eat(b':')?;
            if want(i, &key) {
                self.skip_ws();
                return Some(key_at);
            }
            self.skip_value()?;
            self.eat(b',')?;
        }
        None
    }

    /// In an array starting here, moves to element `n`; returns its offset.
    fn find_element(&mut self, n: usize) -> Option<usize> {
        self.eat(b'[')?;
        for i in 0..=n {
            self.skip_ws();
            if self.peek()? == b']' {
                return None;
            }
            if i == n {
                return Some(self.pos);
            }
            self.skip_value()?;
            self.eat(b',')?;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_keys_members_and_elements() {
        let text = "{\n  \"a\": [1, {\"b\": \"x,]}\"}, [2, 3]],\n  \"c\": {\"d\": 1, \"d\": 2}\n}";
        let p = JsonPath::root().key("a").index(2).index(1);
        assert_eq!(
            locate(text, &p),
            Some(Location {
                line: 2,
                column: 31
            })
        );
        let p = JsonPath::root().key("c").member(1, "d");
        assert_eq!(
            locate(text, &p),
            Some(Location {
                line: 3,
                column: 17
            })
        );
        let p = JsonPath::root().key("a").index(1).key("b");
        assert_eq!(
            locate(text, &p),
            Some(Location {
                line: 2,
                column: 13
            })
        );
        assert_eq!(locate(text, &JsonPath::root().key("zz")), None);
        assert_eq!(locate(text, &JsonPath::root().key("a").index(7)), None);
    }
}
