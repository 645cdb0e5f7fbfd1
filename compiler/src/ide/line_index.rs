//! Positions as the Language Server Protocol counts them: 0-based lines
//! and columns in UTF-16 code units, to and from byte offsets.

/// The line starts of one text, for converting byte offsets to LSP
/// positions in `O(log n)`, and back in `O(log lines)` plus, on a line with
/// characters outside ASCII, the length of that line. (A position counted
/// along its line made the tokens of a one-line clause of 200,000 names
/// quadratic.)
#[derive(Debug, Clone)]
pub struct LineIndex {
    /// Byte offset of each line's first byte (the first is 0).
    starts: Vec<usize>,
    /// The text's length in bytes.
    len: usize,
    /// Byte offset of each character outside ASCII, in order.
    wide: Vec<usize>,
    /// `shrink[k]`: how many more bytes than UTF-16 units the first `k`
    /// characters of `wide` take (`wide.len() + 1` entries).
    shrink: Vec<usize>,
}

/// A 0-based line and UTF-16 column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct LineCol {
    /// The line, from 0.
    pub line: u32,
    /// The column in UTF-16 code units, from 0.
    pub col: u32,
}

impl LineIndex {
    /// The index of `text`. Lines end at `\n`; a `\r` before it counts as
    /// part of the line (as the protocol does for `\r\n`).
    pub fn new(text: &str) -> LineIndex {
        let starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        let mut wide = Vec::new();
        let mut shrink = vec![0];
        if !text.is_ascii() {
            let mut total = 0;
            for (i, c) in text.char_indices().filter(|(_, c)| !c.is_ascii()) {
                wide.push(i);
                total += c.len_utf8() - c.len_utf16();
                shrink.push(total);
            }
        }
        LineIndex {
            starts,
            len: text.len(),
            wide,
            shrink,
        }
    }

    /// How many more bytes than UTF-16 units the text before `offset` (a
    /// character boundary) takes.
    fn shrink_before(&self, offset: usize) -> usize {
        self.shrink[self.wide.partition_point(|&w| w < offset)]
    }

    /// Number of lines (a text ending in a newline has an empty last line).
    pub fn line_count(&self) -> usize {
        self.starts.len()
    }

    /// The position of a byte offset of `text` (the text this index was
    /// made of). An offset inside a character counts as that character's
    /// start; past the end, the end.
    pub fn position(&self, text: &str, offset: usize) -> LineCol {
        let mut offset = offset.min(self.len).min(text.len());
        while offset > 0 && !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.starts.partition_point(|&s| s <= offset).max(1) - 1;
        let start = self.starts[line];
        let col = (offset - start) - (self.shrink_before(offset) - self.shrink_before(start));
        LineCol {
            line: line as u32,
            col: col as u32,
        }
    }

    /// The byte offset of a position in `text`. A column past the line's
    /// end is the line's end (before its `\n`); a column inside a
    /// surrogate pair is the character's start; a line past the last is
    /// the text's end.
    pub fn offset(&self, text: &str, pos: LineCol) -> usize {
        let Some(&start) = self.starts.get(pos.line as usize) else {
            return text.len();
        };
        let end = self
            .starts
            .get(pos.line as usize + 1)
            .map_or(text.len(), |&e| e.saturating_sub(1))
            .min(text.len());
        if text.get(start..end).is_none() {
            return text.len();
        }
        let at = |o: usize| self.wide.partition_point(|&w| w < o);
        let (first, past) = (at(start), at(end));
        let col = pos.col as usize;
        // The UTF-16 units of the line before its wide character `k`.
        let units = |k: usize| (self.wide[k] - start) - (self.shrink[k] - self.shrink[first]);
        // The first wide character past the column (all before it are not).
        let (mut lo, mut hi) = (first, past);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if units(mid) <= col {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        let limit = if lo < past { self.wide[lo] } else { end };
        if lo == first {
            // Only ASCII before the column: a unit is a byte.
            return (start + col).min(limit);
        }
        let k = lo - 1;
        let c = text[self.wide[k]..].chars().next().unwrap_or(' ');
        let u = units(k);
        if col < u + c.len_utf16() {
            // At the character, or inside its surrogate pair.
            return self.wide[k];
        }
        (self.wide[k] + c.len_utf8() + (col - u - c.len_utf16())).min(limit)
    }
}

#[cfg(test)]
mod tests {
    //! Offsets and positions invert each other on text with multi-byte
    //! characters and surrogate pairs.
    use super::*;

    #[test]
    fn positions_count_utf16_units_and_invert_at_every_char_boundary() {
        let text = "ab\nçé 𝄞x\n\r\n  y\nlast";
        let ix = LineIndex::new(text);
        assert_eq!(ix.line_count(), 5);
        let mut expected = LineCol { line: 0, col: 0 };
        for (i, c) in text.char_indices() {
            let p = ix.position(text, i);
            assert_eq!(p, expected, "offset {i}");
            assert_eq!(ix.offset(text, p), i, "offset {i}");
            if c == '\n' {
                expected = LineCol {
                    line: expected.line + 1,
                    col: 0,
                };
            } else {
                expected.col += c.len_utf16() as u32;
            }
        }
        // 𝄞 is two UTF-16 units: the column after it is 2 more.
        let clef = text.find('𝄞').expect("in the text");
        assert_eq!(
            ix.position(text, clef + 4).col,
            ix.position(text, clef).col + 2
        );
        assert_eq!(ix.position(text, text.len()), LineCol { line: 4, col: 4 });
    }

    #[test]
    fn positions_on_a_long_line_are_found_without_walking_it() {
        // 200,000 names on one line, with wide characters among them.
        let text = format!("p :- {}.\n", vec!["qé𝄞"; 200_000].join(" -> "));
        let ix = LineIndex::new(&text);
        let t = std::time::Instant::now();
        let mut last = LineCol { line: 0, col: 0 };
        for (i, _) in text.match_indices('q') {
            let p = ix.position(&text, i);
            assert!(p > last || i == 5, "{p:?} after {last:?}");
            assert_eq!(ix.offset(&text, p), i);
            last = p;
        }
        // "qé𝄞 -> ": 1 + 1 + 2 + 4 units.
        assert_eq!(last.col as usize, 5 + 8 * 199_999);
        assert!(
            t.elapsed() < std::time::Duration::from_secs(20),
            "{:?}",
            t.elapsed()
        );
    }

    #[test]
    fn offsets_of_every_column_are_those_a_walk_along_the_line_finds() {
        for text in [
            "ab\nçé 𝄞x\n\r\n  y\nlast",
            "𝄞𝄞a\né",
            "plain\ntext",
            "aé\n\n𝄞",
        ] {
            let ix = LineIndex::new(text);
            let starts: Vec<usize> = std::iter::once(0)
                .chain(text.match_indices('\n').map(|(i, _)| i + 1))
                .collect();
            for (l, &start) in starts.iter().enumerate() {
                let end = starts.get(l + 1).map_or(text.len(), |e| e - 1);
                for col in 0..12u32 {
                    // The walk: the first character whose units pass `col`.
                    let mut units = 0;
                    let mut want = end;
                    for (i, c) in text[start..end].char_indices() {
                        if units + c.len_utf16() > col as usize {
                            want = start + i;
                            break;
                        }
                        units += c.len_utf16();
                    }
                    let pos = LineCol {
                        line: l as u32,
                        col,
                    };
                    assert_eq!(ix.offset(text, pos), want, "{text:?} {pos:?}");
                }
            }
        }
    }

    #[test]
    fn out_of_range_positions_clamp() {
        let text = "ab\ncd";
        let ix = LineIndex::new(text);
        assert_eq!(ix.offset(text, LineCol { line: 0, col: 99 }), 2);
        assert_eq!(ix.offset(text, LineCol { line: 9, col: 0 }), 5);
        assert_eq!(ix.position(text, 99), LineCol { line: 1, col: 2 });
    }
}
