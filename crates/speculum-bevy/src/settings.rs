//! `SpeculumSettings`: how deep and how many reflection passes.

use bevy::prelude::*;

/// The planner's limits, read every frame (change them at any time).
///
/// ```
/// use speculum_bevy::SpeculumSettings;
/// let settings = SpeculumSettings { max_bounces: 3, ..SpeculumSettings::default() };
/// assert_eq!(settings.budgets.max_passes, 256);
/// ```
#[derive(Resource, Clone, Debug, PartialEq)]
pub struct SpeculumSettings {
    /// Reflections a ray may make (0: mirrors show black).
    pub max_bounces: usize,
    /// The pass budget, the minimum pixels and weight of a pass
    /// ([`speculum::plan::Budgets`]; `stencil_bits` is not used by this
    /// technique, which draws no stencil, but bounds the depth all the same).
    pub budgets: speculum::plan::Budgets,
    /// The first of the render layers the plugin gives its reflection
    /// passes, one each: layers `first_layer ..= first_layer +
    /// budgets.max_passes`. Keep the app's own layers below it.
    pub first_layer: usize,
}

impl Default for SpeculumSettings {
    /// Two bounces, the core's default budgets, layers from 16 on.
    fn default() -> SpeculumSettings {
        SpeculumSettings {
            max_bounces: 2,
            budgets: speculum::plan::Budgets::default(),
            first_layer: 16,
        }
    }
}
