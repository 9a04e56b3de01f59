//! `e` in a train's view: what it shows as CSV files (written atomically) in the export
//! folder, in the formats the command line writes, each with a `# reproduce:` line after its
//! format line: the `backlash` command that writes the same rows (the preset's name and a
//! `--set` for every scalar changed from the loaded preset).

use super::TrainApp;
use crate::files::write_atomic;
use anyhow::Result;
use backlash::train::table;

impl TrainApp {
    /// The `--set` flags that take the loaded preset to the current one (the sweep range is
    /// given apart).
    fn set_flags(&self) -> Vec<String> {
        let mut flags = Vec::new();
        for p in self.preset.parameters() {
            let (Ok(now), loaded) = (self.preset.get(&p.key), self.loaded.get(&p.key)) else { continue };
            if loaded.map_or(true, |l| l != now) {
                flags.push(format!("--set={}={now:?}", p.key));
            }
        }
        flags
    }

    /// The files the view's results make: (name suffix, command, CSV).
    fn export_files(&self) -> Result<Vec<(&'static str, String, String)>> {
        let train = &self.preset.train;
        let base = |command: &str| {
            let mut words = vec!["backlash".to_string(), command.to_string(), format!("--preset={}", self.preset.name)];
            words.extend(self.set_flags());
            words
        };
        let sweep = self.preset.sweep;
        let range =
            [format!("--from={:?}", sweep.from), format!("--to={:?}", sweep.to), format!("--points={}", sweep.points)];
        let mut out = Vec::new();
        // The steady state and the sweeps are the chosen method's; the branch is exact's.
        let method = format!(" --method={}", self.method());
        if let Some((Ok(main), true)) = self.main() {
            let mut words = base("steady");
            if let Some(start) = self.start() {
                let values: Vec<String> = start.iter().map(|x| format!("{x:?}")).collect();
                words.push(format!("--initial={}", values.join(",")));
            }
            let command = words.join(" ") + &method + " --format=csv";
            out.push(("steady", command, table::steady_csv(train, &main.steady)));
        }
        if self.branch_shown() {
            if let Some((key, Ok(b))) = self.held_branch() {
                let mut words = base("branch");
                words.push(format!("--param=omega={:?}:{:?}", key.preset.sweep.from, key.preset.sweep.to));
                out.push(("branch", words.join(" "), table::branch_csv(b, train)));
            }
        } else if let Some(shown) = self.sweep().filter(|s| s.current && s.complete && s.error.is_none()) {
            let mut words = base("sweep");
            words.extend(range.iter().cloned());
            out.push(("sweep", words.join(" ") + &method + " --format=csv", table::sweep_csv(train, shown.rows)));
        }
        // The compare view's table at w, as `backlash compare` on the train writes it.
        if let Some((rows, true)) = self.comparison().filter(|_| self.view == super::TrainView::Compare) {
            let command = base("compare").join(" ") + " --format=csv";
            out.push(("compare", command, table::compare_csv(train, rows)));
        }
        if out.is_empty() {
            anyhow::bail!("nothing to export yet: the results for these parameters are still being computed");
        }
        Ok(out)
    }

    /// `e` in the map view: the map's rows so far, every measure of every cell (as `backlash
    /// map --measure` names them), with the command that writes the whole map; the file name.
    pub fn export_map(&mut self) -> Result<String> {
        use std::fmt::Write;
        let (Some(view), Some((rows, whole))) = (self.map_view(), self.map_rows()) else {
            anyhow::bail!("nothing to export yet: the map is still being computed")
        };
        if rows.is_empty() {
            anyhow::bail!("nothing to export yet: the map is still being computed");
        }
        let (x, y, direction) = (&view.spec.x, &view.spec.y, view.spec.direction.as_str());
        let mut words = vec!["backlash".to_string(), "map".into(), format!("--preset={}", self.preset.name)];
        words.extend(self.set_flags());
        words.extend([format!("--x={x}"), format!("--y={y}"), format!("--direction={direction}")]);
        words.push(format!("--method={}", self.method()));
        let mut text = format!("# map: x {x} y {y} direction {direction}\n# reproduce: {}\n", words.join(" "));
        if !whole {
            let _ = writeln!(text, "# incomplete: {} of {} rows", rows.len(), y.points);
        }
        let mut sorted: Vec<_> = rows.to_vec();
        sorted.sort_by_key(|r| r.index);
        let columns = backlash::map::Column::train_columns(self.preset.train.clearances.len());
        text.push_str(&crate::map_text::cells_csv(&sorted, &columns));
        let path = self.export_dir.join(format!("{}-map.csv", self.preset.name));
        write_atomic(&path, text.as_bytes())?;
        Ok(path.display().to_string())
    }

    /// Writes the files and names them.
    pub fn export(&mut self) -> Result<Vec<String>> {
        let mut written = Vec::new();
        let files = self.export_files()?;
        for (suffix, command, csv) in files {
            let path = self.export_dir.join(format!("{}-{suffix}.csv", self.preset.name));
            // The reproduce line after the format line, which readers of the format expect first.
            let (first, rest) = csv.split_once('\n').unwrap_or((&csv, ""));
            let text = format!("{first}\n# reproduce: {command}\n{rest}");
            write_atomic(&path, text.as_bytes())?;
            written.push(path.display().to_string());
        }
        Ok(written)
    }
}
