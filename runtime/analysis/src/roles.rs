//! The roles a model's spec declares (`ModelInfo::roles`, model-spec/README.md), looked up for an
//! analysis: a model that lacks one is refused with the role, the analysis that needs it and
//! where the spec would declare it. The analyses read channels only through here, never by name.

use std::fmt;

use occupant_generated::{ModelInfo, Occupant};
use occupant_runtime::linear::LinearChannels;

/// One role of [`occupant_generated::Roles`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    BeltForce,
    CrashPulse,
    BeltPayout,
    BeltDisplacement,
    ChestAcceleration,
    ChestVerticalAcceleration,
    ChestLateralAcceleration,
    ChestResultant,
    ChestPosition,
    PelvisHeight,
    HeadAcceleration,
    HeadVerticalAcceleration,
    PelvisAcceleration,
    PelvisVerticalAcceleration,
    HeadLateralPosition,
    PulseAngle,
    ShoulderBelt,
    SeatForces,
    Occupant,
}

impl Role {
    /// Every role, in the order of the spec README's table.
    pub const ALL: [Role; 19] = [
        Role::BeltForce,
        Role::CrashPulse,
        Role::BeltPayout,
        Role::BeltDisplacement,
        Role::ChestAcceleration,
        Role::ChestVerticalAcceleration,
        Role::ChestLateralAcceleration,
        Role::ChestResultant,
        Role::ChestPosition,
        Role::PelvisHeight,
        Role::HeadAcceleration,
        Role::HeadVerticalAcceleration,
        Role::PelvisAcceleration,
        Role::PelvisVerticalAcceleration,
        Role::HeadLateralPosition,
        Role::PulseAngle,
        Role::ShoulderBelt,
        Role::SeatForces,
        Role::Occupant,
    ];

    /// The role's key in the spec's `roles:` section.
    pub fn key(self) -> &'static str {
        match self {
            Role::BeltForce => "belt_force",
            Role::CrashPulse => "crash_pulse",
            Role::BeltPayout => "belt_payout",
            Role::BeltDisplacement => "belt_displacement",
            Role::ChestAcceleration => "chest_acceleration",
            Role::ChestVerticalAcceleration => "chest_vertical_acceleration",
            Role::ChestLateralAcceleration => "chest_lateral_acceleration",
            Role::ChestResultant => "chest_resultant",
            Role::ChestPosition => "chest_position",
            Role::PelvisHeight => "pelvis_height",
            Role::HeadAcceleration => "head_acceleration",
            Role::HeadVerticalAcceleration => "head_vertical_acceleration",
            Role::PelvisAcceleration => "pelvis_acceleration",
            Role::PelvisVerticalAcceleration => "pelvis_vertical_acceleration",
            Role::HeadLateralPosition => "head_lateral_position",
            Role::PulseAngle => "pulse_angle",
            Role::ShoulderBelt => "shoulder_belt",
            Role::SeatForces => "seat_forces",
            Role::Occupant => "occupant",
        }
    }

    /// What the role names, for messages.
    pub fn meaning(self) -> &'static str {
        match self {
            Role::BeltForce => "the force input the belt-force controller sets",
            Role::CrashPulse => "the field input of the vehicle's deceleration",
            Role::BeltPayout => "the coordinate of the webbing paid out of the retractor",
            Role::BeltDisplacement => "the output of the belt displacement the retractor measures",
            Role::ChestAcceleration => "the output of the chest's forward acceleration",
            Role::ChestVerticalAcceleration => "the output of the chest's vertical acceleration",
            Role::ChestLateralAcceleration => "the output of the chest's lateral acceleration",
            Role::ChestResultant => "the output of the chest's resultant acceleration",
            Role::ChestPosition => "the output of the chest's forward position",
            Role::PelvisHeight => "the output of the pelvis's height",
            Role::HeadAcceleration => "the output of the head's forward acceleration",
            Role::HeadVerticalAcceleration => "the output of the head's vertical acceleration",
            Role::PelvisAcceleration => "the output of the pelvis's forward acceleration",
            Role::PelvisVerticalAcceleration => "the output of the pelvis's vertical acceleration",
            Role::HeadLateralPosition => "the output of the head's lateral position",
            Role::PulseAngle => "the parameter of the crash pulse's direction, rad",
            Role::ShoulderBelt => {
                "the coordinate of the belt's position across the shoulder, its range the shoulder's"
            }
            Role::SeatForces => "the outputs of the seat-cushion forces",
            Role::Occupant => "the occupant's bodies",
        }
    }
}

/// A role an analysis needs and the model does not declare.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MissingRole {
    pub model: &'static str,
    /// The spec's file name.
    pub spec_file: &'static str,
    /// Whether the spec declares any role: if not, it has no `roles:` section.
    pub has_roles: bool,
    pub role: Role,
    /// The analysis that needs it (`the crash`, `the estimators`).
    pub analysis: &'static str,
}

impl fmt::Display for MissingRole {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(
            f,
            "model '{}' declares no roles.{} ({}), which {} needs: ",
            self.model,
            self.role.key(),
            self.role.meaning(),
            self.analysis
        )?;
        if self.has_roles {
            write!(
                f,
                "add `{}: ...` to the `roles:` section of {}",
                self.role.key(),
                self.spec_file
            )
        } else {
            write!(
                f,
                "add a top-level `roles:` section with `{}: ...` to {} (model-spec/README.md, `roles`)",
                self.role.key(),
                self.spec_file
            )
        }
    }
}

impl std::error::Error for MissingRole {}

fn missing(info: &ModelInfo, role: Role, analysis: &'static str) -> MissingRole {
    MissingRole {
        model: info.name,
        spec_file: info.spec_file,
        has_roles: info.roles != occupant_generated::Roles::NONE,
        role,
        analysis,
    }
}

/// The index a single-channel role names (into the inputs, coordinates, outputs or, for the
/// pulse angle, parameters).
pub fn index(info: &ModelInfo, role: Role, analysis: &'static str) -> Result<usize, MissingRole> {
    let r = &info.roles;
    let found = match role {
        Role::BeltForce => r.belt_force,
        Role::CrashPulse => r.crash_pulse,
        Role::BeltPayout => r.belt_payout,
        Role::BeltDisplacement => r.belt_displacement,
        Role::ChestAcceleration => r.chest_acceleration,
        Role::ChestVerticalAcceleration => r.chest_vertical_acceleration,
        Role::ChestLateralAcceleration => r.chest_lateral_acceleration,
        Role::ChestResultant => r.chest_resultant,
        Role::ChestPosition => r.chest_position,
        Role::PelvisHeight => r.pelvis_height,
        Role::HeadAcceleration => r.head_acceleration,
        Role::HeadVerticalAcceleration => r.head_vertical_acceleration,
        Role::PelvisAcceleration => r.pelvis_acceleration,
        Role::PelvisVerticalAcceleration => r.pelvis_vertical_acceleration,
        Role::HeadLateralPosition => r.head_lateral_position,
        Role::PulseAngle => r.pulse_angle,
        Role::ShoulderBelt => r.shoulder_belt,
        Role::SeatForces | Role::Occupant => None,
    };
    found.ok_or_else(|| missing(info, role, analysis))
}

/// The outputs of the seat-cushion forces.
pub fn seat_forces(
    info: &ModelInfo,
    analysis: &'static str,
) -> Result<&'static [usize], MissingRole> {
    info.roles
        .seat_forces
        .ok_or_else(|| missing(info, Role::SeatForces, analysis))
}

/// The occupant's bodies and the parameters of their masses and inertias.
pub fn occupant(info: &ModelInfo, analysis: &'static str) -> Result<Occupant, MissingRole> {
    info.roles
        .occupant
        .ok_or_else(|| missing(info, Role::Occupant, analysis))
}

/// The channels of the paper's LTI model (3): w the crash pulse, u the belt force, z the chest's
/// forward acceleration, y the belt displacement.
pub fn linear_channels(
    info: &ModelInfo,
    analysis: &'static str,
) -> Result<LinearChannels, MissingRole> {
    let index = |role| index(info, role, analysis);
    Ok(LinearChannels {
        w: vec![index(Role::CrashPulse)?],
        u: vec![index(Role::BeltForce)?],
        z: vec![index(Role::ChestAcceleration)?],
        y: vec![index(Role::BeltDisplacement)?],
    })
}
