//! `e`: the current data as CSV files (written atomically) in the export folder.

use super::app::App;
use crate::files::write_atomic;
use anyhow::Result;

/// Writes the time response, spectrum and sweep shown now; returns the file paths.
pub fn export(app: &App) -> Result<Vec<String>> {
    let Some(main) = app.main_result() else { anyhow::bail!("nothing to export yet") };
    let stamp = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
    let stem = format!("backlash-{}-{stamp}", main.method);
    let mut files = Vec::new();
    let mut write = |suffix: &str, text: String| -> Result<()> {
        let path = app.export_dir().join(format!("{stem}-{suffix}.csv"));
        write_atomic(&path, text.as_bytes())?;
        files.push(path.display().to_string());
        Ok(())
    };
    let mut time = String::from("t,d,v\n");
    for (t, s) in main.times.iter().zip(&main.states) {
        time.push_str(&format!("{t:?},{:?},{:?}\n", s[0], s[1]));
    }
    write("time", time)?;
    let mut spectrum = String::from("frequency,amplitude,phase\n");
    for ((f, a), p) in main.spectrum.frequencies.iter().zip(&main.spectrum.amplitudes).zip(&main.spectrum.phases) {
        spectrum.push_str(&format!("{f:?},{a:?},{p:?}\n"));
    }
    write("spectrum", spectrum)?;
    if !app.sweep_points().is_empty() {
        let mut sweep = String::from("omega,direction,amplitude,max,min,mean,rms,h1,h2,h3,period,stable\n");
        for p in app.sweep_points() {
            let opt = |x: Option<String>| x.unwrap_or_default();
            sweep.push_str(&format!(
                "{:?},{},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{},{}\n",
                p.omega,
                p.curve.as_str(),
                p.amplitude,
                p.max,
                p.min,
                p.mean,
                p.rms,
                p.h1,
                p.h2,
                p.h3,
                opt(p.period.map(|x| x.to_string())),
                opt(p.stable.map(|x| x.to_string()))
            ));
        }
        write("sweep", sweep)?;
    }
    Ok(files)
}
