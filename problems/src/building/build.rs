//! The catalogue's builder of `building-tmd`: one objective ([`BuildingTmd`]) or a
//! front of several ([`BuildingTmdFront`]).

use tmdopt_algorithms::Problem;

use super::config::{BuildingTmdConfig, ObjectiveName};
use super::pareto::BuildingTmdFront;
use super::problem::BuildingTmd;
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
            .position(|t| matches!(t.floor, super::config::FloorChoice::Range { .. }))
        {
            return Err(ConfigError::param(
                format!("tmd[{i}].floor"),
                "a TMD placed by the optimiser works with one objective (not with `objectives`): give one floor",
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
