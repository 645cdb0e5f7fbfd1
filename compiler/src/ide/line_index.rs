//! Positions as the Language Server Protocol counts them: 0-based lines
//! and columns in UTF-16 code units, to and from byte offsets.

/// The line starts of one text, for converting byte offsets to LSP
/// positions and back in `O(log lines)` plus the length of one line.
#[derive(Debug, Clone)]
pub struct LineIndex {
    /// Byte offset of each line's first byte (the first is 0).
    starts: Vec<usize>,
    /// The text's length in bytes.
    len: usize,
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
        LineIndex {
            starts,
            len: text.len(),
        }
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
        let col: usize = text
            .get(start..offset)
            .map_or(0, |s| s.chars().map(char::len_utf16).sum());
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
        let Some(line) = text.get(start..end) else {
            return text.len();
        };
        let mut units = 0usize;
        for (i, c) in line.char_indices() {
            let next = units + c.len_utf16();
            if next > pos.col as usize {
                return start + i;
            }
            units = next;
        }
        end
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
    fn out_of_range_positions_clamp() {
        let text = "ab\ncd";
        let ix = LineIndex::new(text);
        assert_eq!(ix.offset(text, LineCol { line: 0, col: 99 }), 2);
        assert_eq!(ix.offset(text, LineCol { line: 9, col: 0 }), 5);
        assert_eq!(ix.position(text, 99), LineCol { line: 1, col: 2 });
    }
}
