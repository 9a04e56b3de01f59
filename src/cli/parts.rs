//! An output made of parts computed at once (a sweep down beside a sweep up, a diagram's
//! chunks on the thread pool) and written in order without holding them: part 0 goes to the
//! output as it comes, every later part to a spool file of its own until the parts before it
//! are out.

use super::map::spool::Spool;
use crate::files::Destination;
use anyhow::Result;
use backlash::{Control, Error};
use std::sync::Mutex;

pub struct Parts<'a> {
    /// The output, and its start until it is written (with the first item of part 0, or at
    /// the end: an error before any item leaves standard output empty).
    direct: Mutex<(Destination, Option<String>)>,
    /// Parts 1, 2, ... (index part - 1), each made when its first text comes.
    spools: Mutex<Vec<Option<Spool>>>,
    failure: Mutex<Option<anyhow::Error>>,
    control: &'a Control,
}

impl<'a> Parts<'a> {
    /// The output `out`, which starts with `begin`.
    pub fn new(out: Destination, begin: String, control: &'a Control) -> Parts<'a> {
        Parts { direct: Mutex::new((out, Some(begin))), spools: Mutex::default(), failure: Mutex::default(), control }
    }

    /// Hands on the text `text(first)` of the next item of `part` (`first`: the first item of
    /// the whole output, which only part 0 can hold). A failed write, or a reader gone, stops
    /// the whole computation: the control is cancelled.
    pub fn push(&self, part: usize, text: impl FnOnce(bool) -> String) -> backlash::Result<()> {
        use std::io::Write;
        if part == 0 {
            let mut direct = self.direct.lock().unwrap_or_else(|p| p.into_inner());
            let (out, begin) = &mut *direct;
            let first = begin.is_some();
            let text = begin.take().unwrap_or_default() + &text(first);
            out.write_all(text.as_bytes()).map_err(|e| self.fail(e.into()))?;
            if out.closed() {
                self.control.cancel();
                return Err(Error::Cancelled);
            }
            return Ok(());
        }
        let mut spools = self.spools.lock().unwrap_or_else(|p| p.into_inner());
        if spools.len() < part {
            spools.resize_with(part, || None);
        }
        let slot = &mut spools[part - 1];
        if slot.is_none() {
            let spool = Spool::new(part, 0.0).map_err(|e| {
                self.fail(anyhow::anyhow!("no temporary file for a part of the output can be made: {e}"))
            })?;
            *slot = Some(spool);
        }
        let spool = slot.as_mut().expect("made above");
        spool
            .push(&text(false))
            .map_err(|e| self.fail(anyhow::anyhow!("cannot write a part of the output to its temporary file: {e}")))
    }

    fn fail(&self, e: anyhow::Error) -> Error {
        self.failure.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(e);
        self.control.cancel();
        Error::Cancelled
    }

    /// After the computation (`done`): the later parts after part 0, in order, then `end`,
    /// and the output committed. A write that failed is the error; a reader gone ends it
    /// quietly; else the computation's own error.
    pub fn finish<T>(self, done: backlash::Result<T>, end: impl FnOnce(&T) -> String) -> Result<()> {
        use std::io::Write;
        if let Some(e) = self.failure.into_inner().unwrap_or_else(|p| p.into_inner()) {
            return Err(e);
        }
        let (mut out, begin) = self.direct.into_inner().unwrap_or_else(|p| p.into_inner());
        if out.closed() {
            return out.commit();
        }
        let value = done?;
        out.write_all(begin.unwrap_or_default().as_bytes())?;
        for spool in self.spools.into_inner().unwrap_or_else(|p| p.into_inner()).into_iter().flatten() {
            spool.drain(false, &mut |lines| Ok(out.write_all(lines.as_bytes())?))?;
        }
        out.write_all(end(&value).as_bytes())?;
        out.commit()
    }
}
