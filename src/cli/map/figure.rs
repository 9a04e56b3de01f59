//! A map's figure: the regime of one column and a heat map of another, read back from the
//! map's cell lines (so `map --plot` and `merge --plot` draw the same), with a gear pair's
//! rattle thresholds over it.

use super::header::Header;
use crate::map_text::measure_value;
use crate::plot::{self, Target};
use anyhow::{bail, Result};
use backlash::map::{Column, MapSpec, Measure};
use backlash::{Control, Error};

/// What a map's figure colours: the regime (of clearance `clearance` where a train's map has
/// several), and beside it `--plot-measure` (one of the map's columns), else the amplitude of
/// the same clearance, else the first numeric column.
pub fn figure_columns(
    columns: &[Column],
    chosen: Option<&str>,
    clearance: Option<usize>,
) -> Result<(Option<Column>, Option<Column>)> {
    let regimes: Vec<Column> = columns.iter().copied().filter(|c| c.measure == Measure::Regime).collect();
    let regime = regimes.iter().copied().find(|c| c.clearance == clearance).or(regimes.first().copied());
    let own = regime.map_or(clearance, |r| r.clearance);
    let heat = match chosen {
        None => {
            let numeric = || columns.iter().copied().find(|c| !c.measure.is_categorical());
            let amplitude = columns.iter().copied().find(|c| c.measure == Measure::Amplitude && c.clearance == own);
            amplitude.or_else(numeric)
        }
        Some(name) => {
            let found = Column::parse(name).ok().filter(|c| columns.contains(c));
            let Some(c) = found else {
                let names: Vec<String> = columns.iter().map(Column::name).collect();
                bail!("--plot-measure {name}: the map has no such column (it has {})", names.join(","));
            };
            Some(c)
        }
    };
    if regime.is_none() && heat.is_none() {
        bail!("--plot: the map has neither the regime nor a numeric measure to colour");
    }
    Ok((regime, heat))
}

/// The figure of a map from its header and cell lines (missing cells stay empty).
pub fn figure(
    header: &Header,
    lines: &str,
    chosen: Option<&str>,
    clearance: Option<usize>,
    curves: Vec<Curve>,
) -> Result<plot::Figure> {
    let (x, y) = (header.axis("x")?, header.axis("y")?);
    let columns = header.columns()?;
    let (regime, heat) = figure_columns(&columns, chosen, clearance)?;
    let place = |c: Column| columns.iter().position(|m| *m == c);
    let cells = x.points * y.points;
    let (mut regimes, mut values) = (vec![None; cells], vec![None; cells]);
    let step = if x.points > 1 { (x.to - x.from) / (x.points - 1) as f64 } else { 1.0 };
    for line in lines.lines() {
        let fields: Vec<&str> = line.splitn(columns.len() + 4, ',').collect();
        let row = fields.first().and_then(|r| r.parse::<usize>().ok());
        let at = fields.get(1).and_then(|v| v.parse::<f64>().ok());
        // The cell's column from its x: the grid's values are from + step i.
        let column = at.map(|v| ((v - x.from) / step).round()).filter(|c| *c >= 0.0 && *c < x.points as f64);
        let (Some(row), Some(column)) = (row, column) else { continue };
        let cell = row * x.points + column as usize;
        if cell >= cells {
            continue;
        }
        let text = |c: Column| place(c).and_then(|i| fields.get(3 + i)).copied().unwrap_or("");
        if let Some(c) = regime {
            regimes[cell] = measure_value(Measure::Regime, text(c));
        }
        if let Some(c) = heat {
            values[cell] = measure_value(c.measure, text(c));
        }
    }
    let method = header.field("method")?;
    let of = match regime.and_then(|c| c.clearance) {
        Some(j) => format!(" of a train, regime of u{}", j + 1),
        None => String::new(),
    };
    let title = format!("Map of the steady state{of} ({method}, rows swept {} along x)", header.field("direction")?);
    let grid = (x.values(), y.values());
    Ok(plot::results::map(title, (&x.key, &y.key), grid, regime.map(|_| regimes), heat.map(|c| (c, values)), curves))
}

/// Cells a figure of a map takes at most (a heat map of more is not readable anyway).
const PLOT_CELLS: usize = 4_000_000;

pub fn check_plot_size(target: &Option<Target>, cells: usize) -> Result<()> {
    if target.is_some() && cells > PLOT_CELLS {
        bail!("--plot: the map has {cells} cells, more than the {PLOT_CELLS} a figure takes; plot a coarser map");
    }
    Ok(())
}

/// A curve drawn over a map: its name and its points (x, y).
pub type Curve = (String, Vec<(f64, f64)>);

/// The rattle thresholds of a gear pair's map window (grazing and fold curves of the exact
/// orbits) for its figure; none, with a note on standard error, where the window or the model
/// cannot take them (an integer axis, a Fourier-series k(t)).
pub fn thresholds(model: &backlash::Model, spec: &MapSpec, control: &Control) -> Result<Vec<Curve>> {
    use backlash::continuation::{thresholds, ContinuationSettings, ParameterRange};
    let axis = |a: &backlash::map::Axis| ParameterRange::new(&a.key, a.from, a.to, model);
    let found = axis(&spec.x)
        .and_then(|x| Ok((x, axis(&spec.y)?)))
        .and_then(|(x, y)| thresholds(model, &x, &y, spec.initial, &ContinuationSettings::default(), control));
    match found {
        Ok(t) => {
            for why in &t.skipped {
                eprintln!("note: map figure: no {why}");
            }
            Ok(plot::results::threshold_curves(&t))
        }
        Err(Error::Cancelled) => Err(Error::Cancelled.into()),
        Err(e) => {
            eprintln!("note: map figure: no rattle thresholds drawn: {e}");
            Ok(Vec::new())
        }
    }
}

/// A train's rattle thresholds over its map's window: where the exact orbits graze each
/// clearance's walls (each side with contact) and fold, each traced by `boundary` from the
/// seeds it finds on the window's edges; an event it cannot trace there is left out with a
/// note on standard error.
pub fn train_thresholds(
    preset: &backlash::train::file::TrainPreset,
    spec: &backlash::train::map::TrainMapSpec,
    control: &Control,
) -> Result<Vec<Curve>> {
    use backlash::continuation::ContinuationSettings;
    use backlash::train::boundary::TrainRange;
    let axis = |a: &backlash::map::Axis| TrainRange { key: a.key.clone(), from: a.from, to: a.to };
    // Curves need not be finer than the map they are drawn over.
    let most = 16 * spec.x.points.max(spec.y.points).max(10);
    let settings = ContinuationSettings { max_points: most, ..ContinuationSettings::default() };
    let found = backlash::train::thresholds::thresholds(
        preset,
        &axis(&spec.x),
        &axis(&spec.y),
        spec.initial.as_ref(),
        &settings,
        control,
        &|_, _, _| {},
    )?;
    for (name, why) in &found.skipped {
        eprintln!("note: map figure: no {name} curve: {why}");
    }
    let curves = found.boundaries.iter().flat_map(|(name, b)| {
        b.curves.iter().map(move |c| (name.clone(), c.points.iter().map(|p| (p.x, p.y)).collect()))
    });
    Ok(curves.collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use backlash::format::DocumentKind;
    use backlash::map::Shard;

    /// A train's map figure colours the chosen clearance's regime and its amplitude, and draws
    /// the threshold curves it is given over both, each named.
    #[test]
    fn a_trains_figure_takes_its_clearance_and_its_curves() {
        let fields = vec![
            ("x", "omega=1.0:2.0:2".to_string()),
            ("y", "mesh.2.half_backlash=0.1:0.2:2".to_string()),
            ("direction", "up".to_string()),
            ("method", "exact".to_string()),
            ("measures", "u1_amplitude,u2_amplitude,period,u1_regime,u2_regime".to_string()),
        ];
        let header = Header::new(DocumentKind::TrainMap, fields, Shard::WHOLE, "name = \"t\"");
        let lines = "0,1.0,0.1,0.5,0.25,1,no_impact,single_sided,\n1,2.0,0.2,0.5,0.75,1,no_impact,double_sided,\n";
        let curves = vec![("grazing drive u2".to_string(), vec![(1.0, 0.1), (2.0, 0.2)])];
        let plot::Figure::Map(map) = figure(&header, lines, None, Some(1), curves.clone()).unwrap() else {
            panic!("a map's figure is a map")
        };
        assert_eq!(map.curves, curves);
        // u2's regime (single_sided 1, double_sided 2) and u2's amplitude, each at its cell.
        assert_eq!(map.regime.unwrap(), [Some(1.0), None, None, Some(2.0)]);
        let (label, values) = map.heat.unwrap();
        assert!(label.starts_with("u2_amplitude"), "{label}");
        assert_eq!(values, [Some(0.25), None, None, Some(0.75)]);
        assert!(map.x_label.contains("frequency") && map.y_label == "mesh.2.half_backlash");
    }
}
