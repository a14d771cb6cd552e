//! The controller behind the C ABI: one of the four moving-frame law variants (dynamic or
//! quasi-static, each plain or with integral action / estimator), its state, the output of the
//! last evaluation (the held command of the sampled-data loop) and the rate-loop setpoint — all
//! in one value that lives in the caller's `AerobatController` memory. The sampled-data
//! semantics are the Rust simulator's: evaluate at t_k, hold, then advance z by the exact
//! zero-order-hold update `Controller::advance_held`. Generic over the scalar the law computes
//! in: `Inner<f64>` behind `AerobatController`, `Inner<f32>` behind `AerobatControllerF32`.

use aerobat_control::{
    AntiWindup, DynamicFeedbackOf, DynamicGains, Estimator, EstimatorKind,
    IntegralDynamicFeedbackOf, IntegralDynamicGains, IntegralQuasiStaticFeedbackOf,
    IntegralQuasiStaticGains, Pole, QuasiStaticFeedbackOf, QuasiStaticGains, RateCommandOf,
    Thresholds,
};
use aerobat_core::{
    ControlError, ControlOutput, Controller, DiagnosticsOf, Real, ReferenceSampleOf,
    RigidBodyParams, RigidBodyParamsOf, RigidBodyStateOf, Singularity, WrenchOf,
};
use nalgebra::Vector3;

use crate::types::*;

/// A scalar of the ABI (`double` or `float`), with what tells its controllers apart.
pub(crate) trait AbiScalar: Real {
    /// Written first in a created controller of this scalar; anything else there is not one.
    const CREATED_TAG: u64;
    /// Largest |RᵀR − I| entry accepted as a rotation.
    const ROTATION_TOLERANCE: f64;
}

impl AbiScalar for f64 {
    const CREATED_TAG: u64 = 0x6165_726f_6261_7431; // "aerobat1"
    const ROTATION_TOLERANCE: f64 = 1e-6;
}

/// A rotation rounded to `float` from an orthonormal `double` one is orthonormal to ≈ 1e-7 per
/// entry, and one normalized in `float` arithmetic to a few times that.
impl AbiScalar for f32 {
    const CREATED_TAG: u64 = 0x6165_726f_6261_7466; // "aerobatf"
    const ROTATION_TOLERANCE: f64 = 1e-5;
}

/// A law with its state and the output of its last evaluation.
pub(crate) struct Slot<T: Real, C: Controller<T>> {
    law: C,
    state: Option<C::State>,
    pending: Option<ControlOutput<C::State, T>>,
}

impl<T: Real, C: Controller<T>> Slot<T, C> {
    fn new(law: C) -> Self {
        Self {
            law,
            state: None,
            pending: None,
        }
    }

    fn reset(&mut self, x: &RigidBodyStateOf<T>, r: &ReferenceSampleOf<T>) {
        self.state = Some(self.law.initial_state(r.t, x, r));
        self.pending = None;
    }

    fn evaluate(
        &mut self,
        x: &RigidBodyStateOf<T>,
        r: &ReferenceSampleOf<T>,
    ) -> Result<(WrenchOf<T>, DiagnosticsOf<T>), Failure> {
        let Some(z) = &self.state else {
            return Err(Failure::Status(AEROBAT_STATUS_NOT_STARTED));
        };
        self.pending = None;
        let out = self.law.evaluate(r.t, x, z, r).map_err(Failure::Control)?;
        let result = (out.wrench, out.diagnostics);
        self.pending = Some(out);
        Ok(result)
    }

    fn advance(&mut self, h: T) -> AerobatStatus {
        match (&self.state, self.pending.take()) {
            (Some(z), Some(out)) => {
                self.state = Some(self.law.advance_held(z, &out, h));
                AEROBAT_STATUS_OK
            }
            (None, _) => AEROBAT_STATUS_NOT_STARTED,
            (Some(_), None) => AEROBAT_STATUS_NO_EVALUATION,
        }
    }
}

/// The four law variants.
// Inline by design: the controller lives in fixed caller memory, there is nothing to box into.
#[allow(clippy::large_enum_variant)]
pub(crate) enum Law<T: Real> {
    Dynamic(Slot<T, DynamicFeedbackOf<T>>),
    QuasiStatic(Slot<T, QuasiStaticFeedbackOf<T>>),
    IntegralDynamic(Slot<T, IntegralDynamicFeedbackOf<T>>),
    IntegralQuasiStatic(Slot<T, IntegralQuasiStaticFeedbackOf<T>>),
}

/// Why an evaluation failed: a law's error or an ABI-level status.
pub(crate) enum Failure {
    Control(ControlError),
    Status(AerobatStatus),
}

impl Failure {
    /// The status code, and the margin of a singular configuration (NaN otherwise).
    pub(crate) fn status(&self) -> (AerobatStatus, f64) {
        match self {
            Self::Status(s) => (*s, f64::NAN),
            Self::Control(ControlError::Singular {
                singularity,
                margin,
            }) => (
                match singularity {
                    Singularity::FreeFall => AEROBAT_STATUS_SINGULAR_FREE_FALL,
                    Singularity::AntipodalThrust => AEROBAT_STATUS_SINGULAR_ANTIPODAL,
                    Singularity::OrthogonalThrust => AEROBAT_STATUS_SINGULAR_ORTHOGONAL,
                    _ => AEROBAT_STATUS_SINGULAR_OTHER,
                },
                *margin,
            ),
            Self::Control(ControlError::ReferenceOrder { .. }) => {
                (AEROBAT_STATUS_REFERENCE_ORDER, f64::NAN)
            }
            Self::Control(ControlError::NonFinite { .. }) => (AEROBAT_STATUS_NON_FINITE, f64::NAN),
        }
    }
}

/// What lives in an `AerobatController` (`Inner<f64>`) or an `AerobatControllerF32`
/// (`Inner<f32>`).
#[repr(C)]
pub(crate) struct Inner<T: Real> {
    /// [`AbiScalar::CREATED_TAG`]; first, so it can be read before the rest.
    pub(crate) tag: u64,
    law: Law<T>,
    /// The rate-loop setpoint ω_cmd, body coordinates, rad/s.
    omega_command_body: Vector3<T>,
    /// The ω̇ of the last evaluation (held until the next advance).
    omega_dot_pending: Option<Vector3<T>>,
}

const _: () = assert!(core::mem::size_of::<Inner<f64>>() <= AEROBAT_CONTROLLER_SIZE);
const _: () = assert!(core::mem::align_of::<Inner<f64>>() <= AEROBAT_CONTROLLER_ALIGN);
const _: () = assert!(core::mem::align_of::<AerobatController>() == AEROBAT_CONTROLLER_ALIGN);
const _: () = assert!(core::mem::size_of::<Inner<f32>>() <= AEROBAT_CONTROLLER_F32_SIZE);
const _: () = assert!(core::mem::align_of::<Inner<f32>>() <= AEROBAT_CONTROLLER_ALIGN);
const _: () = assert!(core::mem::align_of::<AerobatControllerF32>() == AEROBAT_CONTROLLER_ALIGN);

impl<T: AbiScalar> Inner<T> {
    /// Builds the controller a configuration describes.
    pub(crate) fn from_config(config: &AerobatConfig) -> Result<Self, AerobatStatus> {
        let params = RigidBodyParams::new(config.mass, matrix3(&config.inertia_body))
            .map_err(|_| AEROBAT_STATUS_INVALID_VEHICLE)?;
        let thresholds = Thresholds::new(
            config.free_fall_threshold,
            config.antipodal_threshold,
            config.orthogonal_threshold,
        )
        .map_err(|_| AEROBAT_STATUS_INVALID_LIMIT)?;
        let estimator_kind = match config.estimator {
            AEROBAT_ESTIMATOR_NONE => None,
            AEROBAT_ESTIMATOR_THRUST_SCALE => Some(EstimatorKind::ThrustScale),
            AEROBAT_ESTIMATOR_DISTURBANCE => Some(EstimatorKind::Disturbance),
            AEROBAT_ESTIMATOR_BOTH => Some(EstimatorKind::Both),
            _ => return Err(AEROBAT_STATUS_INVALID_LAW),
        };
        let mut buffers = PoleBuffers::default();
        let position = buffers.position.fill(&config.position_poles)?;
        let along = buffers.along.fill(&config.along_poles)?;
        let twist = buffers.twist.fill(&config.twist_poles)?;
        let estimator = match estimator_kind {
            None => None,
            Some(kind) => Some(
                if config.estimator_poles.count == 0 {
                    Estimator::new(
                        kind,
                        &[Pole::Real(aerobat_control::DEFAULT_ESTIMATOR_POLE); 2],
                    )
                } else {
                    Estimator::new(kind, buffers.estimator.fill(&config.estimator_poles)?)
                }
                .map_err(|_| AEROBAT_STATUS_INVALID_POLES)?,
            ),
        };
        let order = |poles: &[Pole]| poles.iter().map(Pole::order).sum::<usize>();
        let law = match config.law {
            AEROBAT_LAW_DYNAMIC => {
                if order(position) == 4 && order(twist) == 2 && estimator.is_none() {
                    let gains = DynamicGains::from_poles(position, twist)
                        .map_err(|_| AEROBAT_STATUS_INVALID_POLES)?;
                    Law::Dynamic(Slot::new(
                        DynamicFeedbackOf::new(params, gains).with_thresholds(thresholds),
                    ))
                } else {
                    let gains = IntegralDynamicGains::from_poles(position, twist)
                        .map_err(|_| AEROBAT_STATUS_INVALID_POLES)?;
                    let mut law = IntegralDynamicFeedbackOf::new(params, gains)
                        .with_thresholds(thresholds)
                        .with_anti_windup(anti_windup(&config.anti_windup)?);
                    if let Some(e) = estimator {
                        law = law.with_estimator(e);
                    }
                    Law::IntegralDynamic(Slot::new(law))
                }
            }
            AEROBAT_LAW_QUASI_STATIC => {
                if order(along) == 2
                    && order(position) == 4
                    && order(twist) == 2
                    && estimator.is_none()
                {
                    let gains = QuasiStaticGains::from_poles(along, position, twist)
                        .map_err(|_| AEROBAT_STATUS_INVALID_POLES)?;
                    Law::QuasiStatic(Slot::new(
                        QuasiStaticFeedbackOf::new(params, gains).with_thresholds(thresholds),
                    ))
                } else {
                    let gains = IntegralQuasiStaticGains::from_poles(along, position, twist)
                        .map_err(|_| AEROBAT_STATUS_INVALID_POLES)?;
                    let mut law = IntegralQuasiStaticFeedbackOf::new(params, gains)
                        .with_thresholds(thresholds)
                        .with_anti_windup(anti_windup(&config.anti_windup)?);
                    if let Some(e) = estimator {
                        law = law.with_estimator(e);
                    }
                    Law::IntegralQuasiStatic(Slot::new(law))
                }
            }
            _ => return Err(AEROBAT_STATUS_INVALID_LAW),
        };
        Ok(Self {
            tag: T::CREATED_TAG,
            law,
            omega_command_body: Vector3::zeros(),
            omega_dot_pending: None,
        })
    }

    /// The law's own model.
    fn params(&self) -> &RigidBodyParamsOf<T> {
        match &self.law {
            Law::Dynamic(s) => s.law.params(),
            Law::QuasiStatic(s) => s.law.params(),
            Law::IntegralDynamic(s) => s.law.params(),
            Law::IntegralQuasiStatic(s) => s.law.params(),
        }
    }

    /// The law's initial state at `x`, `r`; the rate setpoint starts at the measured ω.
    pub(crate) fn reset(&mut self, x: &RigidBodyStateOf<T>, r: &ReferenceSampleOf<T>) {
        match &mut self.law {
            Law::Dynamic(s) => s.reset(x, r),
            Law::QuasiStatic(s) => s.reset(x, r),
            Law::IntegralDynamic(s) => s.reset(x, r),
            Law::IntegralQuasiStatic(s) => s.reset(x, r),
        }
        self.omega_command_body = x.omega_body;
        self.omega_dot_pending = None;
    }

    /// One evaluation; its output is held for [`Inner::advance`].
    pub(crate) fn evaluate(
        &mut self,
        x: &RigidBodyStateOf<T>,
        r: &ReferenceSampleOf<T>,
    ) -> Result<(WrenchOf<T>, DiagnosticsOf<T>), Failure> {
        self.omega_dot_pending = None;
        let result = match &mut self.law {
            Law::Dynamic(s) => s.evaluate(x, r),
            Law::QuasiStatic(s) => s.evaluate(x, r),
            Law::IntegralDynamic(s) => s.evaluate(x, r),
            Law::IntegralQuasiStatic(s) => s.evaluate(x, r),
        }?;
        Ok(result)
    }

    /// One evaluation as a rate-loop command.
    pub(crate) fn evaluate_rates(
        &mut self,
        x: &RigidBodyStateOf<T>,
        r: &ReferenceSampleOf<T>,
    ) -> Result<(RateCommandOf<T>, DiagnosticsOf<T>), Failure> {
        let (wrench, diagnostics) = self.evaluate(x, r)?;
        let command =
            RateCommandOf::from_wrench(self.params(), x, &wrench, &self.omega_command_body);
        self.omega_dot_pending = Some(command.omega_dot_body);
        Ok((command, diagnostics))
    }

    /// Advances the law's state (and the rate setpoint) over the hold interval `h`.
    pub(crate) fn advance(&mut self, h: T) -> AerobatStatus {
        if !(h.is_finite() && h > T::zero()) {
            return AEROBAT_STATUS_INVALID_PERIOD;
        }
        let status = match &mut self.law {
            Law::Dynamic(s) => s.advance(h),
            Law::QuasiStatic(s) => s.advance(h),
            Law::IntegralDynamic(s) => s.advance(h),
            Law::IntegralQuasiStatic(s) => s.advance(h),
        };
        if status == AEROBAT_STATUS_OK {
            // The setpoint integrates the held ω̇ of a rate evaluation; after a wrench
            // evaluation it follows the measured rate instead (set by the next reset).
            if let Some(omega_dot) = self.omega_dot_pending.take() {
                self.omega_command_body += omega_dot * h;
            }
        }
        status
    }
}

/// Room for the pole lists of one configuration.
#[derive(Default)]
struct PoleBuffers {
    position: PoleBuffer,
    along: PoleBuffer,
    twist: PoleBuffer,
    estimator: PoleBuffer,
}

struct PoleBuffer([Pole; AEROBAT_MAX_POLES]);

impl Default for PoleBuffer {
    fn default() -> Self {
        Self([Pole::Real(0.0); AEROBAT_MAX_POLES])
    }
}

impl PoleBuffer {
    /// The poles of `list` as [`Pole`]s, or `INVALID_POLES` for a count above the maximum.
    fn fill(&mut self, list: &AerobatPoles) -> Result<&[Pole], AerobatStatus> {
        let count = usize::try_from(list.count).map_err(|_| AEROBAT_STATUS_INVALID_POLES)?;
        let (Some(out), Some(input)) = (self.0.get_mut(..count), list.poles.get(..count)) else {
            return Err(AEROBAT_STATUS_INVALID_POLES);
        };
        for (o, p) in out.iter_mut().zip(input) {
            *o = if p.im == 0.0 {
                Pole::Real(p.re)
            } else {
                Pole::ConjugatePair { re: p.re, im: p.im }
            };
        }
        Ok(out)
    }
}

/// The anti-windup limits of a configuration.
fn anti_windup(a: &AerobatAntiWindup) -> Result<AntiWindup, AerobatStatus> {
    AntiWindup::new(
        a.acceleration,
        a.angular_acceleration,
        [a.thrust_scale_min, a.thrust_scale_max],
        a.disturbance,
    )
    .and_then(|w| w.with_thrust_range(a.thrust_min, a.thrust_max))
    .map_err(|_| AEROBAT_STATUS_INVALID_LIMIT)
}

/// A row-major `double[9]` as a matrix.
pub(crate) fn matrix3(m: &[f64; 9]) -> nalgebra::Matrix3<f64> {
    nalgebra::Matrix3::new(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8])
}
