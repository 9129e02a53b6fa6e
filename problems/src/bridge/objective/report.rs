//! What `bridge-tmd` reports of a design: the metrics of its worst crossing and the
//! details (tuning, strokes, contact or wheel loads, car-body comfort, warnings).

use super::{check_time_step, code_limit_daf, contact_warning, tuning, BridgeTmd, Performance};

impl tmdopt_algorithms::Report for BridgeTmd {
    fn metrics(&self, x: &[f64]) -> Vec<(String, f64)> {
        match self.worst(x, true) {
            Ok((i, p)) => self.metrics_of(i, &p),
            Err(_) => Vec::new(),
        }
    }

    /// The metrics, and per TMD its tuning (frequency ratio f = ω_TMD/ω₁ to the bridge's
    /// first mode, damping ratio ζ = c/(2√(k·m))) and largest stroke (mm); per axle the
    /// smallest contact force (N) and whether contact was lost, with a warning then (under
    /// bilateral contact only: [`contact_warning`]) and when a TMD's frequency is too
    /// coarsely resolved by the time step.
    fn details(&self, x: &[f64]) -> serde_json::Map<String, serde_json::Value> {
        self.details_of(x)
    }
}
impl BridgeTmd {
    /// Whether the vehicle stands on tyres (a road vehicle): only then do the road-bridge
    /// quantities (NBR 7187's DAF limit, tyre contact forces) apply; a train of moving
    /// forces has neither, a train of coaches has wheels ([`BridgeTmd::on_wheels`]).
    fn on_tyres(&self) -> bool {
        let v = self.crossing.vehicle();
        v.bodies.is_empty() && v.axles.iter().any(|a| a.tyre.is_some())
    }

    /// Whether the vehicle is a train of interacting coaches (car bodies on wheelsets).
    fn on_wheels(&self) -> bool {
        !self.crossing.vehicle().bodies.is_empty()
    }

    /// The vehicle of case `i` of [`BridgeTmd::worst`].
    fn case_vehicle(&self, i: usize) -> &crate::bridge::model::vehicle::Vehicle {
        match i {
            0 => self.crossing.vehicle(),
            i => self.others[i - 1].crossing.vehicle(),
        }
    }

    /// The metrics of the worst crossing `i` with performance `p`.
    fn metrics_of(&self, i: usize, p: &Performance) -> Vec<(String, f64)> {
        vec![
            ("dynamic_max_mm".into(), p.d_max * 1e3),
            ("static_max_mm".into(), self.case_d_static(i) * 1e3),
            ("daf".into(), p.daf),
            (
                // A road-bridge code (NBR 7187): NaN (null in JSON) for moving forces.
                "code_limit_daf".into(),
                if self.on_tyres() {
                    code_limit_daf(self.crossing.beam().span())
                } else {
                    f64::NAN
                },
            ),
            ("max_acceleration".into(), p.max_acceleration),
            (
                "max_deck_acceleration".into(),
                p.max_deck_acceleration.map_or(f64::NAN, |a| a.0),
            ),
            ("max_stroke_mm".into(), p.max_stroke * 1e3),
        ]
        .into_iter()
        .chain(
            p.max_car_body_acceleration
                .map(|a| ("max_car_body_acceleration_m_s2".into(), a)),
        )
        .chain((!self.others.is_empty()).then(|| ("worst_speed".into(), self.case_label(i).0)))
        .collect()
    }

    /// [`tmdopt_algorithms::Report::details`]: the worst crossing is found once and serves the metrics and
    /// the rest.
    fn details_of(&self, x: &[f64]) -> serde_json::Map<String, serde_json::Value> {
        use serde_json::{json, Value};
        let Ok((worst, p)) = self.worst(x, true) else {
            return serde_json::Map::new();
        };
        let mut out: serde_json::Map<String, Value> = self
            .metrics_of(worst, &p)
            .into_iter()
            .map(|(k, v)| (k, Value::from(v)))
            .collect();
        out.insert("superposition".into(), json!(self.superposition()));
        if !self.others.is_empty() {
            let (speed, train) = self.case_label(worst);
            out.insert("crossings".into(), json!(self.case_count()));
            out.insert("worst_speed".into(), json!(speed));
            if let Some(t) = train {
                out.insert("worst_train".into(), json!(t));
            }
        }
        if let Some((_, node)) = p.max_deck_acceleration {
            out.insert("max_deck_acceleration_node".into(), json!(node));
        }
        let tmds = self.tmds_at(x);
        out.insert(
            "tmd_nodes".into(),
            json!(tmds.iter().map(|t| t.at).collect::<Vec<_>>()),
        );
        let (f, zeta): (Vec<f64>, Vec<f64>) = tuning(&tmds, self.crossing.beam().omega1())
            .into_iter()
            .map(|t| (t.frequency_ratio, t.damping_ratio))
            .unzip();
        let mm: Vec<f64> = p.tmd_max_stroke.iter().map(|s| s * 1e3).collect();
        out.insert("max_acceleration_m_s2".into(), json!(p.max_acceleration));
        out.insert("tmd_frequency_ratio".into(), json!(f));
        out.insert("tmd_damping_ratio".into(), json!(zeta));
        out.insert("tmd_max_stroke_mm".into(), json!(mm));
        out.insert("tmd_max_force_n".into(), json!(p.tmd_max_force));
        if self.parameters.is_some() {
            // The design variables are the spread's or the budget's: each TMD as built.
            let each = |f: fn(&super::Tmd) -> f64| tmds.iter().map(f).collect::<Vec<_>>();
            out.insert("tmd_masses_kg".into(), json!(each(|t| t.mass)));
            out.insert("tmd_k_n_m".into(), json!(each(|t| t.k)));
            out.insert("tmd_c_ns_m".into(), json!(each(|t| t.c)));
        }
        if self.on_tyres() {
            out.insert("min_contact_force_n".into(), json!(p.min_contact_force));
            out.insert("contact_lost".into(), json!(p.contact_lost()));
        } else {
            // Moving forces have no tyres: no contact force to report.
            out.insert("min_contact_force_n".into(), Value::Null);
            out.insert("contact_lost".into(), Value::Null);
        }
        let mut warnings = self.warnings.clone();
        if self.on_wheels() {
            // The worst case's wheelsets: their smallest force over their static load,
            // Q/Q₀ (simulate's `min_wheel_load_ratio`), and the car bodies' comfort.
            let ratio = self
                .case_vehicle(worst)
                .axles
                .iter()
                .zip(&p.min_contact_force)
                .filter(|(a, _)| a.load > 0.0)
                .map(|(a, q)| q / a.load)
                .fold(f64::INFINITY, f64::min);
            out.insert("min_wheel_load_ratio".into(), json!(ratio));
            out.insert("wheel_contact_lost".into(), json!(ratio <= 0.0));
            if ratio <= 0.0 {
                warnings.push(format!(
                    "a wheel lost contact (smallest Q/Q0 = {ratio:.2}): the bilateral contact holds \
                     it on the rail, so the result is not physical from there on"
                ));
            }
            if let Some(a) = p.max_car_body_acceleration {
                out.insert(
                    "car_body_comfort".into(),
                    json!(
                        crate::bridge::model::en1990::Comfort::of_acceleration(a).map_or(
                            "below-acceptable",
                            crate::bridge::model::en1990::Comfort::name
                        )
                    ),
                );
            }
        }
        // The resolved basis: a later change of the default cannot silently change what
        // a recorded result meant.
        out.insert("bridge_modes".into(), json!(self.crossing.modes()));
        // The step used: the resolved one when the config says `dt = "auto"`.
        out.insert("dt_s".into(), json!(self.crossing.dt()));
        if self.on_tyres() {
            warnings.extend(contact_warning(
                self.crossing.contact(),
                &p.min_contact_force,
            ));
        }
        if let Err(e) = check_time_step(&self.crossing, &tmds) {
            warnings.push(e.to_string());
        }
        if !warnings.is_empty() {
            out.insert("warnings".into(), json!(warnings));
        }
        out
    }
}
