//! A row's cell lines on their way to the output: written to an unnamed temporary file as
//! they are computed, so a row takes the same memory whatever its length, and read back in
//! increasing x (a row swept down computes them in decreasing x).

use std::fs::File;
use std::io::{BufWriter, Read, Seek, SeekFrom, Write};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Bytes read back at a time.
const BLOCK: usize = 1 << 16;

pub struct Spool {
    /// The row's place on the y axis and its y, for the cell lines.
    pub index: usize,
    pub y: f64,
    file: BufWriter<File>,
}

impl Spool {
    /// A new spool in the temporary folder, its name removed at once where the system allows
    /// (the file lives until it is closed, and no signal can leave it behind).
    pub fn new(index: usize, y: f64) -> std::io::Result<Spool> {
        static COUNT: AtomicUsize = AtomicUsize::new(0);
        let n = COUNT.fetch_add(1, Ordering::Relaxed);
        let path = std::env::temp_dir().join(format!(".backlash-map-row.{}.{n}.tmp", std::process::id()));
        let file = std::fs::OpenOptions::new().read(true).write(true).create_new(true).open(&path)?;
        let _ = std::fs::remove_file(&path);
        Ok(Spool { index, y, file: BufWriter::with_capacity(BLOCK, file) })
    }

    pub fn push(&mut self, line: &str) -> std::io::Result<()> {
        self.file.write_all(line.as_bytes())
    }

    /// Hands the lines to `each` in chunks of whole lines: in the order written, or in the
    /// reverse order of the lines where `reversed`.
    pub fn drain(self, reversed: bool, each: &mut dyn FnMut(&str) -> anyhow::Result<()>) -> anyhow::Result<()> {
        let mut file = self.file.into_inner().map_err(|e| e.into_error())?;
        let length = file.seek(SeekFrom::End(0))?;
        let mut block = vec![0u8; BLOCK];
        if !reversed {
            file.seek(SeekFrom::Start(0))?;
            let mut carry: Vec<u8> = Vec::new();
            loop {
                let n = file.read(&mut block)?;
                if n == 0 {
                    break;
                }
                carry.extend_from_slice(&block[..n]);
                // Whole lines go; the part after the last newline waits for the next block.
                if let Some(end) = carry.iter().rposition(|b| *b == b'\n') {
                    let rest = carry.split_off(end + 1);
                    each(std::str::from_utf8(&carry)?)?;
                    carry = rest;
                }
            }
            return if carry.is_empty() { Ok(()) } else { each(std::str::from_utf8(&carry)?) };
        }
        // From the end a block at a time: the lines of each block after its first newline
        // are whole; the part before it joins the block before.
        let mut position = length;
        let mut carry: Vec<u8> = Vec::new();
        while position > 0 {
            let n = (BLOCK as u64).min(position) as usize;
            position -= n as u64;
            file.seek(SeekFrom::Start(position))?;
            file.read_exact(&mut block[..n])?;
            let mut data = block[..n].to_vec();
            data.extend_from_slice(&carry);
            let whole_from =
                if position == 0 { 0 } else { data.iter().position(|b| *b == b'\n').map_or(data.len(), |i| i + 1) };
            carry = data[..whole_from].to_vec();
            let text = std::str::from_utf8(&data[whole_from..])?;
            let mut out = String::with_capacity(text.len());
            for line in text.split_inclusive('\n').rev() {
                out.push_str(line);
            }
            if !out.is_empty() {
                each(&out)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_come_back_in_order_or_reversed_across_blocks() {
        let lines: Vec<String> = (0..30_000).map(|i| format!("{i},{}\n", "x".repeat(i % 7))).collect();
        for reversed in [false, true] {
            let mut spool = Spool::new(0, 0.0).unwrap();
            for l in &lines {
                spool.push(l).unwrap();
            }
            let mut back = String::new();
            spool
                .drain(reversed, &mut |chunk| {
                    assert!(chunk.ends_with('\n'));
                    back.push_str(chunk);
                    Ok(())
                })
                .unwrap();
            let mut want = lines.clone();
            if reversed {
                want.reverse();
            }
            assert_eq!(back, want.concat());
        }
    }
}
