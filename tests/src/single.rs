//! A law that computes in `f32`, flown by the `f64` simulator: [`Single`] wraps any
//! `Controller<f32>` as a `Controller<f64>` the way a flight controller meets the world — the
//! measured state and the reference sample are rounded to `f32` on the way in, the law and its
//! own state stay in `f32` (its state is advanced in `f32` by the law's own `advance_held`, or
//! by the integrator's stages with their weights rounded to `f32`), and the wrench is widened to
//! `f64` on the way out (exactly). Used to measure what single precision costs the designed error
//! dynamics (docs/embedded.md).

use aerobat_core::{
    ControlError, ControlOutput, Controller, Diagnostics, DiagnosticsOf, IntegralReport,
    ReferenceOrder, ReferenceSample, RigidBodyState, Singularity, State, Tangent, Wrench, WrenchOf,
};

/// A `Controller<f32>` flown in an `f64` loop (see the module documentation).
#[derive(Debug, Clone, Copy)]
pub struct Single<C>(pub C);

/// The state (or a tangent) of a `f32` law, as the `f64` simulator integrates it: every `f64`
/// step and weight is rounded to `f32` and the `f32` operation applied.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingleState<Z>(pub Z);

impl<Z: Tangent<f32>> Tangent<f64> for SingleState<Z> {
    fn scale(&mut self, a: f64) {
        self.0.scale(a as f32);
    }
    fn add_scaled(&mut self, a: f64, other: &Self) {
        self.0.add_scaled(a as f32, &other.0);
    }
    fn bracket(&self, other: &Self) -> Self {
        Self(self.0.bracket(&other.0))
    }
    fn is_finite(&self) -> bool {
        self.0.is_finite()
    }
}

impl<Z: State<f32>> State<f64> for SingleState<Z> {
    type Tangent = SingleState<Z::Tangent>;
    fn retract(&self, dx: &Self::Tangent, h: f64) -> Self {
        Self(self.0.retract(&dx.0, h as f32))
    }
    fn is_finite(&self) -> bool {
        self.0.is_finite()
    }
    fn normalize(&mut self) {
        self.0.normalize();
    }
}

fn widen_wrench(w: &WrenchOf<f32>) -> Wrench {
    Wrench::new(f64::from(w.thrust), w.torque_body.map(f64::from))
}

fn widen_diagnostics(d: &DiagnosticsOf<f32>) -> Diagnostics {
    Diagnostics {
        tilt_angle: d.tilt_angle.into(),
        twist_angle: d.twist_angle.into(),
        thrust_axis_alignment: d.thrust_axis_alignment.into(),
        free_fall_margin: d.free_fall_margin.into(),
        singularity_margin: d.singularity_margin.into(),
        position_error_reference: d.position_error_reference.map(f64::from),
    }
}

/// `d` back in `f32` (exact: it was widened from `f32`).
fn narrow_diagnostics(d: &Diagnostics) -> DiagnosticsOf<f32> {
    DiagnosticsOf {
        tilt_angle: d.tilt_angle as f32,
        twist_angle: d.twist_angle as f32,
        thrust_axis_alignment: d.thrust_axis_alignment as f32,
        free_fall_margin: d.free_fall_margin as f32,
        singularity_margin: d.singularity_margin as f32,
        position_error_reference: d.position_error_reference.map(|v| v as f32),
    }
}

impl<C: Controller<f32>> Controller<f64> for Single<C> {
    type State = SingleState<C::State>;

    fn initial_state(&self, t: f64, x: &RigidBodyState, r: &ReferenceSample) -> Self::State {
        SingleState(self.0.initial_state(t as f32, &x.cast(), &r.cast()))
    }
    fn reference_order(&self) -> ReferenceOrder {
        self.0.reference_order()
    }
    fn signed_singular_set(&self) -> Option<Singularity> {
        self.0.signed_singular_set()
    }
    fn integral_report(&self, z: &Self::State) -> Option<IntegralReport> {
        self.0.integral_report(&z.0)
    }
    fn singularity_margin_meaning(&self) -> &'static str {
        self.0.singularity_margin_meaning()
    }
    fn evaluate(
        &self,
        t: f64,
        x: &RigidBodyState,
        z: &Self::State,
        r: &ReferenceSample,
    ) -> Result<ControlOutput<Self::State>, ControlError> {
        let out = self.0.evaluate(t as f32, &x.cast(), &z.0, &r.cast())?;
        Ok(ControlOutput {
            wrench: widen_wrench(&out.wrench),
            state_derivative: SingleState(out.state_derivative),
            diagnostics: widen_diagnostics(&out.diagnostics),
        })
    }
    fn advance_held(
        &self,
        z: &Self::State,
        output: &ControlOutput<Self::State>,
        h: f64,
    ) -> Self::State {
        let single = ControlOutput {
            wrench: WrenchOf::new(
                output.wrench.thrust as f32,
                output.wrench.torque_body.map(|v| v as f32),
            ),
            state_derivative: output.state_derivative.0.clone(),
            diagnostics: narrow_diagnostics(&output.diagnostics),
        };
        SingleState(self.0.advance_held(&z.0, &single, h as f32))
    }
}
