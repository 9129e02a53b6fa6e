//! The catalogue's builder of `building-tmd`: one objective ([`BuildingTmd`]) or a
//! front of several ([`BuildingTmdFront`]).

use tmdopt_algorithms::Problem;

use super::config::ObjectiveName;
use super::pareto::BuildingTmdFront;
use super::problem::BuildingTmd;
use super::tmd_config::BuildingTmdConfig;
use crate::build::{BuildContext, ProblemConfig};
use crate::error::ConfigError;

impl ProblemConfig for BuildingTmdConfig {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Problem>, ConfigError> {
        let Some(objectives) = &self.objectives else {
            return Ok(Box::new(BuildingTmd::new(self, ctx)?));
        };
        if self.objective != ObjectiveName::default() {
            return Err(ConfigError::param(
                "objective",
                "give either `objective` (one) or `objectives` (several), not both",
            ));
        }
        if let Some(i) = self
            .tmd
            .iter()
            .position(|t| matches!(t.floor, super::config::FloorChoice::Range(_)))
        {
            return Err(ConfigError::param(
                format!("tmd[{i}].floor"),
                "a TMD placed by the optimiser works with one objective (not with `objectives`): give one floor",
            ));
        }
        if !self.constraints.is_empty() {
            return Err(ConfigError::param(
                "constraints",
                "limits are constraints of the single-objective problem; a front \
                 (`objectives`) does not take them",
            ));
        }
        let masses_vary = self.tmd.iter().any(|t| t.mass_bounds.is_some());
        Ok(Box::new(crate::front::Front(BuildingTmdFront::new(
            BuildingTmd::new(self, ctx)?,
            objectives,
            masses_vary,
        )?)))
    }
}
