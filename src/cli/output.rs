//! Text forms of the library's results: CSV, JSON and aligned tables.

use super::args::Format;
use backlash::analysis::{Attractor, BifurcationColumn};
use backlash::compare::Comparison;
use backlash::response::FrequencyResponse;
use backlash::spectrum::Spectrum;
use backlash::{Model, State, SteadyState};
use serde_json::json;

fn opt<T: ToString>(x: Option<T>) -> String {
    x.map_or(String::new(), |v| v.to_string())
}

/// Shortest round-trip form, with an exponent for very small or large numbers.
fn num(x: f64) -> String {
    format!("{x:?}")
}

fn pretty(value: &serde_json::Value) -> String {
    let mut s = serde_json::to_string_pretty(value).unwrap_or_default();
    s.push('\n');
    s
}

pub fn trajectory(method: &str, omega: f64, times: &[f64], states: &[State], format: Format) -> String {
    match format {
        Format::Json => pretty(&json!({
            "method": method,
            "omega": omega,
            "t": times,
            "d": states.iter().map(|s| s[0]).collect::<Vec<_>>(),
            "v": states.iter().map(|s| s[1]).collect::<Vec<_>>(),
        })),
        Format::Csv | Format::Table => {
            let mut out = String::from("t,d,v\n");
            for (t, s) in times.iter().zip(states) {
                out.push_str(&format!("{},{},{}\n", num(*t), num(s[0]), num(s[1])));
            }
            out
        }
    }
}

pub fn steady(state: &SteadyState, format: Format) -> String {
    match format {
        Format::Json | Format::Table => pretty(&serde_json::to_value(state).unwrap_or_default()),
        Format::Csv => {
            let mut head = vec![
                "method",
                "omega",
                "period",
                "max",
                "min",
                "mean",
                "amplitude",
                "rms",
                "stable",
                "lyapunov_exponent",
            ]
            .into_iter()
            .map(String::from)
            .collect::<Vec<_>>();
            let mut row = vec![
                state.method.clone(),
                num(state.omega),
                opt(state.period),
                num(state.max),
                num(state.min),
                num(state.mean),
                num(state.amplitude),
                num(state.rms),
                opt(state.stable),
                state.lyapunov_exponent.map_or(String::new(), num),
            ];
            for line in &state.harmonics {
                head.push(format!("h{}", line.order));
                row.push(num(line.amplitude));
            }
            head.push("h_half".into());
            row.push(num(state.subharmonic_half.amplitude));
            format!("{}\n{}\n", head.join(","), row.join(","))
        }
    }
}

pub fn spectrum(method: &str, omega: f64, s: &Spectrum, limit: f64, format: Format) -> String {
    let rows: Vec<usize> = (0..s.frequencies.len()).filter(|&i| s.frequencies[i] <= limit).collect();
    match format {
        Format::Json => pretty(&json!({
            "method": method,
            "omega": omega,
            "frequency": rows.iter().map(|&i| s.frequencies[i]).collect::<Vec<_>>(),
            "amplitude": rows.iter().map(|&i| s.amplitudes[i]).collect::<Vec<_>>(),
            "phase": rows.iter().map(|&i| s.phases[i]).collect::<Vec<_>>(),
        })),
        _ => {
            let mut out = String::from("frequency,order,amplitude,phase\n");
            for i in rows {
                let f = s.frequencies[i];
                out.push_str(&format!("{},{},{},{}\n", num(f), num(f / omega), num(s.amplitudes[i]), num(s.phases[i])));
            }
            out
        }
    }
}

pub fn sweep(response: &FrequencyResponse, format: Format) -> String {
    match format {
        Format::Json => pretty(&serde_json::to_value(response).unwrap_or_default()),
        Format::Csv | Format::Table => {
            let mut out = String::from("omega,direction,amplitude,max,min,mean,rms,h1,h2,h3,period,stable\n");
            for p in &response.points {
                out.push_str(&format!(
                    "{},{},{},{},{},{},{},{},{},{},{},{}\n",
                    num(p.omega),
                    p.curve.as_str(),
                    num(p.amplitude),
                    num(p.max),
                    num(p.min),
                    num(p.mean),
                    num(p.rms),
                    num(p.h1),
                    num(p.h2),
                    num(p.h3),
                    opt(p.period),
                    opt(p.stable)
                ));
            }
            if !response.bifurcations.is_empty() {
                out.push_str("# bifurcations: kind,omega,amplitude\n");
                for b in &response.bifurcations {
                    out.push_str(&format!("# {},{},{}\n", b.kind.as_str(), num(b.omega), num(b.amplitude)));
                }
            }
            out
        }
    }
}

pub fn comparison(model: &Model, rows: &[Comparison], format: Format) -> String {
    match format {
        Format::Json => pretty(&json!({ "omega": model.omega, "methods": rows })),
        Format::Csv => {
            let mut out = String::from(
                "method,omega,period,amplitude,max,min,mean,h1,h2,h3,stable,d_amplitude,d_h1,seconds,error\n",
            );
            for c in rows {
                match &c.steady {
                    Ok(s) => {
                        let h = |k: usize| s.harmonics.get(k).map_or(String::new(), |l| num(l.amplitude));
                        let (da, dh) =
                            c.difference.map_or((String::new(), String::new()), |d| (num(d.amplitude), num(d.h1)));
                        out.push_str(&format!(
                            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},\n",
                            c.method,
                            num(model.omega),
                            opt(s.period),
                            num(s.amplitude),
                            num(s.max),
                            num(s.min),
                            num(s.mean),
                            h(0),
                            h(1),
                            h(2),
                            opt(s.stable),
                            da,
                            dh,
                            num(c.seconds)
                        ));
                    }
                    Err(e) => out.push_str(&format!(
                        "{},{},,,,,,,,,,,,{},\"{}\"\n",
                        c.method,
                        num(model.omega),
                        num(c.seconds),
                        e.replace('"', "'")
                    )),
                }
            }
            out
        }
        Format::Table => {
            let mut out = format!("w = {}  (difference = method - exact)\n", model.omega);
            out.push_str(&format!(
                "{:<13} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11} {:>10} {:>10} {:>9}\n",
                "method", "amplitude", "max", "min", "h1", "h2", "h3", "d ampl.", "d h1", "ms"
            ));
            for c in rows {
                match &c.steady {
                    Ok(s) => {
                        let h = |k: usize| s.harmonics.get(k).map_or(0.0, |l| l.amplitude);
                        let (da, dh) = c.difference.map_or((f64::NAN, f64::NAN), |d| (d.amplitude, d.h1));
                        out.push_str(&format!(
                            "{:<13} {:>11.6} {:>11.6} {:>11.6} {:>11.3e} {:>11.3e} {:>11.3e} {:>10.2e} {:>10.2e} {:>9.2}\n",
                            c.method, s.amplitude, s.max, s.min, h(0), h(1), h(2), da, dh, c.seconds * 1e3
                        ));
                    }
                    Err(e) => out.push_str(&format!("{:<13} error: {e}\n", c.method)),
                }
            }
            for c in rows {
                if let Ok(s) = &c.steady {
                    if let Some(note) = s.details.get("note").and_then(|n| n.as_str()) {
                        out.push_str(&format!("note ({}): {note}\n", c.method));
                    }
                }
            }
            out
        }
    }
}

pub fn poincare(omega: f64, points: &[State], format: Format) -> String {
    match format {
        Format::Json => pretty(&json!({ "omega": omega, "points": points })),
        _ => {
            let mut out = String::from("n,d,v\n");
            for (i, p) in points.iter().enumerate() {
                out.push_str(&format!("{},{},{}\n", i + 1, num(p[0]), num(p[1])));
            }
            out
        }
    }
}

pub fn bifurcation(columns: &[BifurcationColumn], format: Format) -> String {
    match format {
        Format::Json => pretty(&serde_json::to_value(columns).unwrap_or_default()),
        _ => {
            let mut out = String::from("omega,direction,d,v\n");
            for c in columns {
                for p in &c.points {
                    out.push_str(&format!("{},{},{},{}\n", num(c.omega), c.direction.as_str(), num(p[0]), num(p[1])));
                }
            }
            out
        }
    }
}

pub fn attractors(found: &[Attractor]) -> String {
    pretty(&json!({ "attractors": found }))
}
