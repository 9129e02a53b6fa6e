//! Vehicles: the paper's 5-DOF three-axle truck, a 2-DOF quarter car, a 1-DOF sprung mass
//! and a moving constant force. All are described by the same data: small mass, damping
//! and stiffness matrices of the vehicle's own DOFs (measured from static equilibrium,
//! positive upwards) and a list of axles, each with its static load and, unless it is a
//! pure force, a tyre spring–damper from one vehicle DOF to the road or the bridge.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::beam::{non_negative, positive};
use crate::error::ConfigError;

/// Gravity (m/s²), as in the source.
pub const G: f64 = 9.81;

/// Tyre of an axle: a spring–damper between vehicle DOF `dof` and the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tyre {
    /// Vehicle DOF index the tyre hangs from.
    pub dof: usize,
    /// Stiffness (N/m).
    pub k: f64,
    /// Damping (N·s/m).
    pub c: f64,
}

/// An axle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axle {
    /// Position relative to the vehicle's reference point, positive forward (m).
    pub offset: f64,
    /// Static load on the surface (N, downward).
    pub load: f64,
    /// The tyre, or `None` for a moving force.
    pub tyre: Option<Tyre>,
}

/// A validated vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// Short name (`truck`, `quarter-car`, `sprung-mass`, `force`).
    pub kind: &'static str,
    /// Mass matrix of the vehicle DOFs (kg, kg·m²).
    pub mass: DMatrix<f64>,
    /// Suspension damping matrix (N·s/m).
    pub damping: DMatrix<f64>,
    /// Suspension stiffness matrix (N/m).
    pub stiffness: DMatrix<f64>,
    /// Axles, any order.
    pub axles: Vec<Axle>,
}

/// The paper's truck (SPEC §2); every field can be changed in a config.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TruckConfig {
    /// Sprung mass m_s (kg). Defaults to 10 000.
    pub sprung_mass: f64,
    /// Pitch inertia I_s (kg·m²). Defaults to 35 000.
    pub pitch_inertia: f64,
    /// Unsprung masses (kg). Defaults to [530, 530, 320].
    pub unsprung_mass: [f64; 3],
    /// Suspension stiffnesses (N/m). Defaults to [585e3, 585e3, 432e3].
    pub suspension_k: [f64; 3],
    /// Suspension damping (N·s/m). Defaults to [6e3, 6e3, 3e3].
    pub suspension_c: [f64; 3],
    /// Tyre stiffnesses (N/m). Defaults to [1680e3, 1680e3, 840e3].
    pub tyre_k: [f64; 3],
    /// Tyre damping (N·s/m). Defaults to [1e3, 1e3, 1e3].
    pub tyre_c: [f64; 3],
    /// Axle positions from the centre of mass, positive forward (m). Defaults to [−2.5, −1, 4].
    pub axle_positions: [f64; 3],
    /// Shares of the sprung mass carried by each axle (as stated by the source, not in
    /// moment balance with the geometry). Defaults to [0.365, 0.365, 0.27].
    pub load_shares: [f64; 3],
}

impl Default for TruckConfig {
    fn default() -> Self {
        Self {
            sprung_mass: 10_000.0,
            pitch_inertia: 35_000.0,
            unsprung_mass: [530.0, 530.0, 320.0],
            suspension_k: [585e3, 585e3, 432e3],
            suspension_c: [6e3, 6e3, 3e3],
            tyre_k: [1680e3, 1680e3, 840e3],
            tyre_c: [1e3, 1e3, 1e3],
            axle_positions: [-2.5, -1.0, 4.0],
            load_shares: [0.365, 0.365, 0.27],
        }
    }
}

/// Vehicle as written in a config: `[vehicle] type = "truck" | "quarter-car" | "sprung-mass" | "force"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum VehicleConfig {
    /// The paper's 5-DOF truck.
    Truck(TruckConfig),
    /// 2-DOF quarter car: sprung mass on a suspension over an unsprung mass on a tyre.
    QuarterCar {
        /// Sprung mass (kg).
        sprung_mass: f64,
        /// Unsprung mass (kg).
        unsprung_mass: f64,
        /// Suspension stiffness (N/m).
        suspension_k: f64,
        /// Suspension damping (N·s/m).
        #[serde(default)]
        suspension_c: f64,
        /// Tyre stiffness (N/m).
        tyre_k: f64,
        /// Tyre damping (N·s/m).
        #[serde(default)]
        tyre_c: f64,
    },
    /// 1-DOF sprung mass: a mass on a spring–damper that touches the surface.
    SprungMass {
        /// Mass (kg).
        mass: f64,
        /// Spring stiffness (N/m).
        k: f64,
        /// Damping (N·s/m).
        #[serde(default)]
        c: f64,
    },
    /// A moving constant force (no DOF).
    Force {
        /// Force magnitude, downward (N).
        load: f64,
    },
}

impl Default for VehicleConfig {
    fn default() -> Self {
        VehicleConfig::Truck(TruckConfig::default())
    }
}

fn outer(g: &[f64], s: f64, m: &mut DMatrix<f64>) {
    for i in 0..g.len() {
        for j in 0..g.len() {
            m[(i, j)] += s * g[i] * g[j];
        }
    }
}

impl VehicleConfig {
    /// Validates (positive masses and stiffnesses, non-negative damping) and builds the vehicle.
    pub fn check(&self) -> Result<Vehicle, ConfigError> {
        match self {
            VehicleConfig::Truck(t) => {
                positive("vehicle.sprung_mass", t.sprung_mass, "kg")?;
                positive("vehicle.pitch_inertia", t.pitch_inertia, "kg m^2")?;
                for i in 0..3 {
                    positive(
                        &format!("vehicle.unsprung_mass[{i}]"),
                        t.unsprung_mass[i],
                        "kg",
                    )?;
                    positive(
                        &format!("vehicle.suspension_k[{i}]"),
                        t.suspension_k[i],
                        "N/m",
                    )?;
                    non_negative(
                        &format!("vehicle.suspension_c[{i}]"),
                        t.suspension_c[i],
                        "N s/m",
                    )?;
                    positive(&format!("vehicle.tyre_k[{i}]"), t.tyre_k[i], "N/m")?;
                    non_negative(&format!("vehicle.tyre_c[{i}]"), t.tyre_c[i], "N s/m")?;
                    non_negative(&format!("vehicle.load_shares[{i}]"), t.load_shares[i], "-")?;
                    if !t.axle_positions[i].is_finite() {
                        return Err(ConfigError::param(
                            format!("vehicle.axle_positions[{i}]"),
                            format!("must be finite, got {}", t.axle_positions[i]),
                        ));
                    }
                }
                let mut mass = DMatrix::zeros(5, 5);
                mass[(0, 0)] = t.sprung_mass;
                mass[(1, 1)] = t.pitch_inertia;
                let mut k = DMatrix::zeros(5, 5);
                let mut c = DMatrix::zeros(5, 5);
                let mut axles = Vec::new();
                for i in 0..3 {
                    mass[(2 + i, 2 + i)] = t.unsprung_mass[i];
                    let mut g = [0.0; 5];
                    g[0] = -1.0;
                    g[1] = -t.axle_positions[i];
                    g[2 + i] = 1.0;
                    outer(&g, t.suspension_k[i], &mut k);
                    outer(&g, t.suspension_c[i], &mut c);
                    axles.push(Axle {
                        offset: t.axle_positions[i],
                        load: (t.load_shares[i] * t.sprung_mass + t.unsprung_mass[i]) * G,
                        tyre: Some(Tyre {
                            dof: 2 + i,
                            k: t.tyre_k[i],
                            c: t.tyre_c[i],
                        }),
                    });
                }
                Ok(Vehicle {
                    kind: "truck",
                    mass,
                    damping: c,
                    stiffness: k,
                    axles,
                })
            }
            VehicleConfig::QuarterCar {
                sprung_mass,
                unsprung_mass,
                suspension_k,
                suspension_c,
                tyre_k,
                tyre_c,
            } => {
                positive("vehicle.sprung_mass", *sprung_mass, "kg")?;
                positive("vehicle.unsprung_mass", *unsprung_mass, "kg")?;
                positive("vehicle.suspension_k", *suspension_k, "N/m")?;
                non_negative("vehicle.suspension_c", *suspension_c, "N s/m")?;
                positive("vehicle.tyre_k", *tyre_k, "N/m")?;
                non_negative("vehicle.tyre_c", *tyre_c, "N s/m")?;
                let mass = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
                    *sprung_mass,
                    *unsprung_mass,
                ]));
                let mut k = DMatrix::zeros(2, 2);
                let mut c = DMatrix::zeros(2, 2);
                outer(&[-1.0, 1.0], *suspension_k, &mut k);
                outer(&[-1.0, 1.0], *suspension_c, &mut c);
                Ok(Vehicle {
                    kind: "quarter-car",
                    mass,
                    damping: c,
                    stiffness: k,
                    axles: vec![Axle {
                        offset: 0.0,
                        load: (sprung_mass + unsprung_mass) * G,
                        tyre: Some(Tyre {
                            dof: 1,
                            k: *tyre_k,
                            c: *tyre_c,
                        }),
                    }],
                })
            }
            VehicleConfig::SprungMass { mass, k, c } => {
                positive("vehicle.mass", *mass, "kg")?;
                positive("vehicle.k", *k, "N/m")?;
                non_negative("vehicle.c", *c, "N s/m")?;
                Ok(Vehicle {
                    kind: "sprung-mass",
                    mass: DMatrix::from_element(1, 1, *mass),
                    damping: DMatrix::zeros(1, 1),
                    stiffness: DMatrix::zeros(1, 1),
                    axles: vec![Axle {
                        offset: 0.0,
                        load: mass * G,
                        tyre: Some(Tyre {
                            dof: 0,
                            k: *k,
                            c: *c,
                        }),
                    }],
                })
            }
            VehicleConfig::Force { load } => {
                positive("vehicle.load", *load, "N")?;
                Ok(Vehicle {
                    kind: "force",
                    mass: DMatrix::zeros(0, 0),
                    damping: DMatrix::zeros(0, 0),
                    stiffness: DMatrix::zeros(0, 0),
                    axles: vec![Axle {
                        offset: 0.0,
                        load: *load,
                        tyre: None,
                    }],
                })
            }
        }
    }
}

impl Vehicle {
    /// The paper's truck.
    pub fn paper() -> Self {
        VehicleConfig::default()
            .check()
            .expect("paper truck is valid")
    }

    /// Number of vehicle DOFs.
    pub fn dofs(&self) -> usize {
        self.mass.nrows()
    }

    /// Offset of the front axle (m).
    pub fn front_offset(&self) -> f64 {
        self.axles
            .iter()
            .map(|a| a.offset)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Distance from the front axle to the rearmost axle (m).
    pub fn length(&self) -> f64 {
        self.front_offset()
            - self
                .axles
                .iter()
                .map(|a| a.offset)
                .fold(f64::INFINITY, f64::min)
    }

    /// Stiffness on a rigid road: suspension plus tyres (N/m).
    pub fn stiffness_on_rigid_road(&self) -> DMatrix<f64> {
        let mut k = self.stiffness.clone();
        for a in &self.axles {
            if let Some(t) = a.tyre {
                k[(t.dof, t.dof)] += t.k;
            }
        }
        k
    }

    /// Undamped natural frequencies on a rigid road (Hz, ascending).
    pub fn frequencies_hz(&self) -> Vec<f64> {
        if self.dofs() == 0 {
            return Vec::new();
        }
        let (w, _) = super::beam::generalized_eigen(&self.stiffness_on_rigid_road(), &self.mass);
        w.iter().map(|w| w / (2.0 * std::f64::consts::PI)).collect()
    }
}
