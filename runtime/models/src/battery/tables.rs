//! Optional tables of the native packs over the pack temperature and the
//! SoC (`battery.params` of a rint or ecm_2rc vehicle). Each replaces one
//! scalar; a pack without tables runs the scalar model value for value.
//! Lookups are linear / bilinear and held at the grid's edges (clamped,
//! never extrapolated), as the wasm guests' tables are.

use super::solve::PackLimits;
use vehron_core::params::Table;

/// Which coordinates a table reads, from the names of its axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableAxes {
    /// `soc` [1].
    Soc,
    /// `temperature` [K].
    Temperature,
    /// `temperature` [K] × `soc` [1].
    TemperatureSoc,
}

impl TableAxes {
    /// The axis layout of a table, if it is one the packs read.
    pub fn of(t: &Table) -> Option<Self> {
        let names: Vec<(&str, &str)> = t.axes.iter().map(|a| (a.name.as_str(), a.unit.as_str())).collect();
        match names.as_slice() {
            [("soc", "1")] => Some(Self::Soc),
            [("temperature", "K")] => Some(Self::Temperature),
            [("temperature", "K"), ("soc", "1")] => Some(Self::TemperatureSoc),
            _ => None,
        }
    }
}

/// A table with its axis layout, read at (pack temperature, SoC).
#[derive(Debug, Clone, PartialEq)]
pub struct PackTable {
    table: Table,
    axes: TableAxes,
}

impl PackTable {
    /// `None` when the axes are not one of [`TableAxes`] (the config layer
    /// refuses those, located, before a model is built).
    pub fn new(table: Table) -> Option<Self> {
        TableAxes::of(&table).map(|axes| Self { table, axes })
    }

    #[inline]
    pub fn at(&self, temp_k: f64, soc: f64) -> f64 {
        match self.axes {
            TableAxes::Soc => self.table.at(&[soc]),
            TableAxes::Temperature => self.table.at(&[temp_k]),
            TableAxes::TemperatureSoc => self.table.at(&[temp_k, soc]),
        }
    }
}

/// Every table a native pack reads; `None` keeps the scalar.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PackTables {
    pub ocv_v: Option<PackTable>,
    pub r0_ohm: Option<PackTable>,
    pub r1_ohm: Option<PackTable>,
    pub c1_f: Option<PackTable>,
    pub r2_ohm: Option<PackTable>,
    pub c2_f: Option<PackTable>,
    /// Ceilings on the terminal power, W (>= 0), besides the current,
    /// voltage and SoC limits.
    pub max_charge_power_w: Option<PackTable>,
    pub max_discharge_power_w: Option<PackTable>,
    /// Ceilings on the current, A (>= 0), besides the C-rate limits.
    pub max_charge_current_a: Option<PackTable>,
    pub max_discharge_current_a: Option<PackTable>,
}

impl PackTables {
    /// The slot for the parameter `name` (the config layer lists the names
    /// each model reads, `vehron_config::battery_checks::NATIVE_TABLES`).
    pub fn slot(&mut self, name: &str) -> Option<&mut Option<PackTable>> {
        Some(match name {
            "ocv_table_v" => &mut self.ocv_v,
            "r0_table_ohm" => &mut self.r0_ohm,
            "r1_table_ohm" => &mut self.r1_ohm,
            "c1_table_f" => &mut self.c1_f,
            "r2_table_ohm" => &mut self.r2_ohm,
            "c2_table_f" => &mut self.c2_f,
            "max_charge_power_table_w" => &mut self.max_charge_power_w,
            "max_discharge_power_table_w" => &mut self.max_discharge_power_w,
            "max_charge_current_table_a" => &mut self.max_charge_current_a,
            "max_discharge_current_table_a" => &mut self.max_discharge_current_a,
            _ => return None,
        })
    }

    /// Whether an RC branch has a table, so its exponentials change with
    /// the operating point.
    pub fn rc_varies(&self) -> bool {
        self.r1_ohm.is_some() || self.c1_f.is_some() || self.r2_ohm.is_some() || self.c2_f.is_some()
    }

    /// What [`PackTables::power_ceilings_w`] returns without either table.
    pub const NO_CEILINGS_W: (f64, f64) = (f64::INFINITY, f64::INFINITY);

    /// No table is set: every lookup returns its scalar (or no bound).
    pub fn is_empty(&self) -> bool {
        let Self { ocv_v, r0_ohm, r1_ohm, c1_f, r2_ohm, c2_f, max_charge_power_w, max_discharge_power_w, max_charge_current_a, max_discharge_current_a } = self;
        [ocv_v, r0_ohm, r1_ohm, c1_f, r2_ohm, c2_f, max_charge_power_w, max_discharge_power_w, max_charge_current_a, max_discharge_current_a].iter().all(|t| t.is_none())
    }

    /// Terminal power ceilings (discharge, charge) at a point, W.
    #[inline]
    pub fn power_ceilings_w(&self, temp_k: f64, soc: f64) -> (f64, f64) {
        let at = |t: &Option<PackTable>| t.as_ref().map_or(f64::INFINITY, |t| t.at(temp_k, soc).max(0.0));
        (at(&self.max_discharge_power_w), at(&self.max_charge_power_w))
    }
}

impl PackTables {
    /// `lim` with its current limits lowered to the current tables' values
    /// at the point (unchanged, bit for bit, without those tables).
    #[inline]
    pub fn limits_at(&self, lim: &PackLimits, temp_k: f64, soc: f64) -> PackLimits {
        let at = |t: &Option<PackTable>| t.as_ref().map_or(f64::INFINITY, |t| t.at(temp_k, soc).max(0.0));
        PackLimits {
            max_charge_current_a: lim.max_charge_current_a.min(at(&self.max_charge_current_a)),
            max_discharge_current_a: lim.max_discharge_current_a.min(at(&self.max_discharge_current_a)),
            ..*lim
        }
    }
}

/// `x` or the table's value at the point.
#[inline]
pub(crate) fn or_table(x: f64, t: &Option<PackTable>, temp_k: f64, soc: f64) -> f64 {
    t.as_ref().map_or(x, |t| t.at(temp_k, soc))
}

#[cfg(test)]
mod tests {
    use super::*;
    use vehron_core::params::TableAxis;

    fn axis(name: &str, unit: &str, points: &[f64]) -> TableAxis {
        TableAxis { name: name.into(), unit: unit.into(), points: points.to_vec() }
    }

    #[test]
    fn axes_are_read_by_name_and_unit() {
        let soc = Table { axes: vec![axis("soc", "1", &[0.0, 1.0])], values: vec![1.0, 2.0] };
        assert_eq!(PackTable::new(soc.clone()).unwrap().at(400.0, 0.5), 1.5);
        let temp = Table { axes: vec![axis("temperature", "K", &[250.0, 300.0])], values: vec![1.0, 2.0] };
        assert_eq!(PackTable::new(temp).unwrap().at(275.0, 0.9), 1.5);
        let celsius = Table { axes: vec![axis("temperature", "degC", &[0.0, 30.0])], values: vec![1.0, 2.0] };
        assert_eq!(PackTable::new(celsius), None);
        let swapped = Table { axes: vec![axis("soc", "1", &[0.0, 1.0]), axis("temperature", "K", &[250.0, 300.0])], values: vec![1.0; 4] };
        assert_eq!(PackTable::new(swapped), None);
    }
}
