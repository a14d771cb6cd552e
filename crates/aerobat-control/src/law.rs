//! The laws of this crate by name, and the one place that turns a run-time choice of law into a
//! concrete controller type: [`ControllerKind`] (the names files and command lines use),
//! [`Law`] (a designed law of any kind), [`LawVisitor`] (a generic function over
//! `C: Controller` that [`Law::visit`] calls with the concrete law), and [`ControllerConfig`]
//! (the kind and every law's poles, with the crate's defaults, as a scenario file writes them;
//! `serde` feature), whose [`ControllerConfig::build`] designs the law.
//!
//! Both enums and the visit are generated from one list (`laws!` below), so a new law is its own
//! file, one line of that list and one arm of [`ControllerConfig::build`].

use aerobat_core::{Controller, RigidBodyParams, State};

use crate::baselines::IntegralLee;
use crate::baselines::{
    BrescianiniController, BrescianiniGains, DEFAULT_ATTITUDE_POLE, EulerCascade, EulerGains,
    InertialQuasiStatic, LeeController, LeeGains, MellingerController, MellingerGains,
};
use crate::dynamic::DynamicFeedback;
use crate::error::ControlDesignError;
use crate::gains::{DEFAULT_POLE, DynamicGains, Pole, QuasiStaticGains, ScalarGains};
use crate::integral::{
    Estimator, EstimatorKind, IntegralDynamicFeedback, IntegralDynamicGains, IntegralGains,
    IntegralQuasiStaticFeedback, IntegralQuasiStaticGains,
};
use crate::quasi_static::QuasiStaticFeedback;

/// A generic function over the concrete law type, called by [`Law::visit`] (the simulator is
/// generic over its controller; this is how a run-time choice reaches it without a match per
/// caller).
///
/// # Example
/// ```
/// use aerobat_control::{ControllerConfig, ControllerKind, LawVisitor};
/// use aerobat_core::{Controller, ReferenceOrder, RigidBodyParams};
/// struct Order;
/// impl LawVisitor for Order {
///     type Output = ReferenceOrder;
///     fn visit<C: Controller + Copy + core::fmt::Debug>(self, law: C) -> ReferenceOrder {
///         law.reference_order()
///     }
/// }
/// let model = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
/// let built = ControllerConfig::default().build(ControllerKind::Lee, model)?;
/// assert_eq!(built.law.visit(Order), ReferenceOrder::Snap);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait LawVisitor {
    /// What the visit returns.
    type Output;
    /// Called with the concrete law. Every law, its state and the state's tangent are plain
    /// thread-safe data (`Send + Sync + 'static`), so a visitor may move them to other threads;
    /// an implementation may leave those bounds off when it does not need them.
    fn visit<C>(self, law: C) -> Self::Output
    where
        C: Controller + Copy + core::fmt::Debug + Send + Sync + 'static,
        C::State: Send + Sync,
        <C::State as State>::Tangent: Send + Sync;
}

/// Generates [`ControllerKind`], [`Law`] and the dispatch [`Law::visit`] from one list.
macro_rules! laws {
    ($(
        $(#[doc = $doc:literal])*
        $variant:ident($law:ty) = $name:literal, $description:literal;
    )+
    @variants {$(
        $(#[doc = $xdoc:literal])*
        $xvariant:ident($xlaw:ty) => $xkind:ident;
    )*}) => {
        /// The control laws of this crate, by the name files and command lines use.
        ///
        /// # Example
        /// ```
        /// use aerobat_control::ControllerKind;
        /// assert_eq!(ControllerKind::QuasiStatic.name(), "quasi-static");
        /// assert_eq!("quasi-static".parse::<ControllerKind>(), Ok(ControllerKind::QuasiStatic));
        /// assert_eq!(ControllerKind::ALL[0], ControllerKind::Dynamic);
        /// ```
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum ControllerKind {
            $($(#[doc = $doc])* $variant,)+
        }

        impl ControllerKind {
            /// Every kind, in the order `aerobat compare` runs them.
            pub const ALL: &'static [ControllerKind] = &[$(Self::$variant),+];

            /// The name used in files and on the command line.
            #[must_use]
            pub fn name(self) -> &'static str {
                match self {
                    $(Self::$variant => $name,)+
                }
            }

            /// One line describing the law.
            #[must_use]
            pub fn description(self) -> &'static str {
                match self {
                    $(Self::$variant => $description,)+
                }
            }
        }

        /// A designed control law of any [`ControllerKind`], ready to run.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub enum Law {
            $($(#[doc = $doc])* $variant($law),)+
            $($(#[doc = $xdoc])* $xvariant($xlaw),)*
        }

        impl Law {
            /// The kind of this law.
            #[must_use]
            pub fn kind(&self) -> ControllerKind {
                match self {
                    $(Self::$variant(_) => ControllerKind::$variant,)+
                    $(Self::$xvariant(_) => ControllerKind::$xkind,)*
                }
            }

            /// Calls `visitor` with the concrete law: the one dispatch from a run-time choice
            /// of law to a concrete controller type.
            pub fn visit<V: LawVisitor>(&self, visitor: V) -> V::Output {
                match self {
                    $(Self::$variant(law) => visitor.visit(*law),)+
                    $(Self::$xvariant(law) => visitor.visit(*law),)*
                }
            }
        }
    };
}

laws! {
    /// The moving-frame dynamic feedback (§4.1).
    Dynamic(DynamicFeedback) = "dynamic", "moving-frame dynamic feedback (Konz & Rudolph §4.1)";
    /// The moving-frame quasi-static feedback (§4.2).
    QuasiStatic(QuasiStaticFeedback) = "quasi-static",
        "moving-frame quasi-static feedback (Konz & Rudolph §4.2)";
    /// Lee et al.'s geometric SE(3) controller (baseline).
    Lee(LeeController) = "lee", "Lee et al. geometric SE(3) tracking (baseline)";
    /// The inertial-frame quasi-static feedback (baseline).
    Inertial(InertialQuasiStatic) = "inertial", "inertial-frame quasi-static feedback (baseline)";
    /// The Euler-angle cascade (baseline).
    Euler(EulerCascade) = "euler", "Euler-angle cascade (baseline)";
    /// Mellinger & Kumar's controller as the Crazyflie flies it (baseline).
    Mellinger(MellingerController) = "mellinger",
        "Mellinger & Kumar with integral terms, as the Crazyflie flies it (baseline)";
    /// Brescianini & D'Andrea's tilt-prioritized attitude control (baseline).
    Brescianini(BrescianiniController) = "brescianini",
        "Brescianini & D'Andrea tilt-prioritized attitude control on a geometric position loop (baseline)";
    @variants {
        /// The dynamic feedback with integral action and/or the estimator (5 `position_poles`,
        /// 3 `delta_poles` or an `[controller.estimator]`).
        IntegralDynamic(IntegralDynamicFeedback) => Dynamic;
        /// The quasi-static feedback with integral action and/or the estimator.
        IntegralQuasiStatic(IntegralQuasiStaticFeedback) => QuasiStatic;
        /// Lee's law with the integral term of Goodarzi, Lee & Lee (3 `translation_poles`).
        IntegralLee(IntegralLee) => Lee;
    }
}

impl ControllerKind {
    /// The names of every kind, comma-separated.
    #[must_use]
    pub fn names() -> String {
        let names: Vec<&str> = Self::ALL.iter().map(|k| k.name()).collect();
        names.join(", ")
    }
}

impl core::fmt::Display for ControllerKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

impl core::str::FromStr for ControllerKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .iter()
            .copied()
            .find(|k| k.name() == s)
            .ok_or_else(|| format!("unknown controller `{s}`; allowed: {}", Self::names()))
    }
}

impl Law {
    /// `true` for the laws with integral and estimator states (their trace has the extra
    /// columns of `aerobat_sim::trace::INTEGRAL_COLUMNS`).
    #[must_use]
    pub fn has_integral_states(&self) -> bool {
        matches!(
            self,
            Self::IntegralDynamic(_) | Self::IntegralQuasiStatic(_) | Self::IntegralLee(_)
        )
    }

    /// What the law's [`aerobat_core::Diagnostics::singularity_margin`] measures
    /// ([`Controller::singularity_margin_meaning`] of the concrete law).
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{ControllerConfig, ControllerKind};
    /// use aerobat_core::RigidBodyParams;
    /// let model = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
    /// let built = ControllerConfig::default().build(ControllerKind::Dynamic, model)?;
    /// assert!(built.law.singularity_margin_meaning().starts_with("1 + D_zz"));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn singularity_margin_meaning(&self) -> &'static str {
        struct Meaning;
        impl LawVisitor for Meaning {
            type Output = &'static str;
            fn visit<C: Controller + Copy + core::fmt::Debug>(self, law: C) -> &'static str {
                law.singularity_margin_meaning()
            }
        }
        self.visit(Meaning)
    }
}

/// The controller of a scenario: the kind to fly and the poles of every law (each law reads its
/// own lists, so one configuration serves every kind, as `aerobat compare` needs). Defaults:
/// kind `dynamic`, every pole at [`DEFAULT_POLE`] except the baselines' attitude loops at
/// [`DEFAULT_ATTITUDE_POLE`]. With the `serde` feature it reads the `[controller]` table of a
/// scenario file (unknown keys rejected, a pole written as a number or `{ re, im }`).
///
/// # Example
/// ```
/// use aerobat_control::{ControllerConfig, ControllerKind, Pole};
/// use aerobat_core::RigidBodyParams;
/// let config = ControllerConfig {
///     attitude_poles: vec![Pole::Real(-15.0)],
///     ..ControllerConfig::default()
/// };
/// let err = config.validate().unwrap_err();
/// assert_eq!(err.key, "attitude_poles");
/// let model = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
/// let built = ControllerConfig::default().build(ControllerKind::Lee, model)?;
/// assert_eq!(built.poles[0].0, "translation");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct ControllerConfig {
    /// The kind to fly.
    pub kind: ControllerKind,
    /// Dynamic feedback: 4 poles of (19) on each world axis, or 5 to add the integral of d.
    pub position_poles: Vec<Pole>,
    /// Moving-frame and inertial laws: 2 poles of the torsion dynamics (17), or 3 (moving-frame
    /// laws) to add the integral of δ.
    pub delta_poles: Vec<Pole>,
    /// Quasi-static and inertial laws: 2 poles of (21a) along ē_z, or 3 (quasi-static) to add
    /// the integral of d̄ᶻ.
    pub along_poles: Vec<Pole>,
    /// Quasi-static and inertial laws: 4 poles of (21b) along ē_x, ē_y, or 5 (quasi-static) to
    /// add the integral of d̄ˣ, d̄ʸ.
    pub lateral_poles: Vec<Pole>,
    /// Cascade baselines: 2 poles of the translational loop, or 3 (Lee) to add the integral
    /// term of Goodarzi, Lee & Lee.
    pub translation_poles: Vec<Pole>,
    /// Cascade baselines: 2 poles of the attitude loop.
    pub attitude_poles: Vec<Pole>,
    /// The online estimate of the moving-frame laws (`[controller.estimator]`), none by default.
    pub estimator: Option<EstimatorConfig>,
}

/// The `[controller.estimator]` table: what to estimate and the two poles of the estimator's
/// error dynamics (default a double pole at [`DEFAULT_ESTIMATOR_POLE`](crate::integral::DEFAULT_ESTIMATOR_POLE)).
///
/// # Example
/// ```
/// use aerobat_control::{ControllerConfig, ControllerKind, EstimatorConfig, EstimatorKind, Pole};
/// use aerobat_core::RigidBodyParams;
/// let config = ControllerConfig {
///     position_poles: vec![Pole::Real(-1.5); 5],
///     estimator: Some(EstimatorConfig { kind: EstimatorKind::ThrustScale, poles: vec![Pole::Real(-4.0); 2] }),
///     ..ControllerConfig::default()
/// };
/// let model = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
/// let built = config.build(ControllerKind::Dynamic, model)?;
/// assert!(built.law.has_integral_states());
/// assert_eq!(built.poles.last().unwrap().0, "estimator");
/// let lee = config.build(ControllerKind::Lee, model).unwrap_err();
/// assert_eq!(lee.key, "estimator");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct EstimatorConfig {
    /// `"thrust-scale"`, `"disturbance"` or `"both"`.
    pub kind: EstimatorKind,
    /// The two poles of the estimator's error dynamics.
    #[cfg_attr(feature = "serde", serde(default = "default_estimator_poles"))]
    pub poles: Vec<Pole>,
}

#[cfg(feature = "serde")]
fn default_estimator_poles() -> Vec<Pole> {
    vec![Pole::Real(crate::integral::DEFAULT_ESTIMATOR_POLE); 2]
}

impl EstimatorConfig {
    fn estimator(&self) -> Result<Estimator, ControllerConfigError> {
        Estimator::new(self.kind, &self.poles).map_err(|source| ControllerConfigError {
            key: "estimator.poles",
            source,
        })
    }
}

impl Default for ControllerConfig {
    fn default() -> Self {
        Self {
            kind: ControllerKind::Dynamic,
            position_poles: vec![Pole::Real(DEFAULT_POLE); 4],
            delta_poles: vec![Pole::Real(DEFAULT_POLE); 2],
            along_poles: vec![Pole::Real(DEFAULT_POLE); 2],
            lateral_poles: vec![Pole::Real(DEFAULT_POLE); 4],
            translation_poles: vec![Pole::Real(DEFAULT_POLE); 2],
            attitude_poles: vec![Pole::Real(DEFAULT_ATTITUDE_POLE); 2],
            estimator: None,
        }
    }
}

/// A pole list of a [`ControllerConfig`] that cannot be designed: `key` names the field (e.g.
/// `"delta_poles"`), `source` says why (its `index`, where it has one, is the position in that
/// list).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {source}")]
pub struct ControllerConfigError {
    /// The field of [`ControllerConfig`].
    pub key: &'static str,
    /// The design error.
    #[source]
    pub source: ControlDesignError,
}

/// A law designed from a [`ControllerConfig`], with the pole lists it was designed from (short
/// names, e.g. `"translation"`, for summaries).
#[derive(Debug, Clone, PartialEq)]
pub struct BuiltLaw {
    /// The law.
    pub law: Law,
    /// (name, poles) of every list the law reads, in the order of the configuration.
    pub poles: Vec<(&'static str, Vec<Pole>)>,
}

impl ControllerConfig {
    /// Designs the gains of every pole list (order, finiteness and stability), naming the first
    /// list that fails.
    pub fn validate(&self) -> Result<(), ControllerConfigError> {
        design_integral::<4, 5>("position_poles", &self.position_poles)?;
        design_integral::<2, 3>("delta_poles", &self.delta_poles)?;
        design_integral::<2, 3>("along_poles", &self.along_poles)?;
        design_integral::<4, 5>("lateral_poles", &self.lateral_poles)?;
        design_integral::<2, 3>("translation_poles", &self.translation_poles)?;
        design::<2>("attitude_poles", &self.attitude_poles)?;
        if let Some(estimator) = &self.estimator {
            estimator.estimator()?;
        }
        Ok(())
    }

    /// The key an error of this configuration points at: the pole list, the pole
    /// (`"delta_poles[1]"`) where the error has an index, and the part of a conjugate pair
    /// (`"delta_poles[0].im"`) that is not finite.
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{ControllerConfig, Pole};
    /// let config = ControllerConfig {
    ///     delta_poles: vec![Pole::ConjugatePair { re: -1.0, im: f64::NAN }, Pole::Real(-1.0)],
    ///     ..ControllerConfig::default()
    /// };
    /// let err = config.validate().unwrap_err();
    /// assert_eq!(config.error_key(&err), "delta_poles[0].im");
    /// ```
    #[must_use]
    pub fn error_key(&self, err: &ControllerConfigError) -> String {
        let list = err.key;
        let poles: &[Pole] = match list {
            "position_poles" => &self.position_poles,
            "delta_poles" => &self.delta_poles,
            "along_poles" => &self.along_poles,
            "lateral_poles" => &self.lateral_poles,
            "translation_poles" => &self.translation_poles,
            "attitude_poles" => &self.attitude_poles,
            _ => &[],
        };
        match err.source {
            ControlDesignError::UnstablePole { index, .. }
            | ControlDesignError::NegligiblePole { index, .. } => format!("{list}[{index}]"),
            ControlDesignError::NonFinitePole { index, re, .. } => {
                match (poles.get(index), re.is_finite()) {
                    (Some(Pole::ConjugatePair { .. }), true) => format!("{list}[{index}].im"),
                    (Some(Pole::ConjugatePair { .. }), false) => format!("{list}[{index}].re"),
                    _ => format!("{list}[{index}]"),
                }
            }
            _ => list.to_string(),
        }
    }

    /// Designs the law `kind` (usually `self.kind`; `aerobat compare` builds every kind from
    /// one configuration) for the controller's model `model`.
    pub fn build(
        &self,
        kind: ControllerKind,
        model: RigidBodyParams,
    ) -> Result<BuiltLaw, ControllerConfigError> {
        self.validate()?;
        // After `validate` the constructors cannot fail; an error is still reported, against
        // the first list the law reads.
        let at = |key: &'static str| move |source| ControllerConfigError { key, source };
        self.check_options(kind)?;
        let (law, poles) = match kind {
            ControllerKind::Dynamic => {
                let mut poles = vec![
                    ("position", self.position_poles.clone()),
                    ("delta", self.delta_poles.clone()),
                ];
                let gains =
                    IntegralDynamicGains::from_poles(&self.position_poles, &self.delta_poles)
                        .map_err(at("position_poles"))?;
                let integral = gains.position()[0].has_integral() || gains.twist().has_integral();
                let law = match (&self.estimator, integral) {
                    (None, false) => Law::Dynamic(DynamicFeedback::new(
                        model,
                        DynamicGains::from_poles(&self.position_poles, &self.delta_poles)
                            .map_err(at("position_poles"))?,
                    )),
                    (estimator, _) => {
                        let mut law = IntegralDynamicFeedback::new(model, gains);
                        if let Some(e) = estimator {
                            law = law.with_estimator(e.estimator()?);
                            poles.push(("estimator", e.poles.clone()));
                        }
                        Law::IntegralDynamic(law)
                    }
                };
                (law, poles)
            }
            ControllerKind::QuasiStatic => {
                let mut poles = self.quasi_static_poles();
                let gains = IntegralQuasiStaticGains::from_poles(
                    &self.along_poles,
                    &self.lateral_poles,
                    &self.delta_poles,
                )
                .map_err(at("along_poles"))?;
                let integral = gains.along().has_integral()
                    || gains.lateral()[0].has_integral()
                    || gains.twist().has_integral();
                let law = match (&self.estimator, integral) {
                    (None, false) => Law::QuasiStatic(QuasiStaticFeedback::new(
                        model,
                        self.quasi_static_gains()?,
                    )),
                    (estimator, _) => {
                        let mut law = IntegralQuasiStaticFeedback::new(model, gains);
                        if let Some(e) = estimator {
                            law = law.with_estimator(e.estimator()?);
                            poles.push(("estimator", e.poles.clone()));
                        }
                        Law::IntegralQuasiStatic(law)
                    }
                };
                (law, poles)
            }
            // The inertial-frame law is the quasi-static solve in world coordinates: same poles.
            ControllerKind::Inertial => (
                Law::Inertial(InertialQuasiStatic::new(model, self.quasi_static_gains()?)),
                self.quasi_static_poles(),
            ),
            ControllerKind::Lee => {
                let translation =
                    IntegralGains::<2, 3>::design("translation_poles", &self.translation_poles)
                        .map_err(at("translation_poles"))?;
                let law = if translation.has_integral() {
                    Law::IntegralLee(IntegralLee::new(
                        model,
                        translation,
                        design::<2>("attitude_poles", &self.attitude_poles)?,
                    ))
                } else {
                    Law::Lee(LeeController::new(
                        model,
                        LeeGains::from_poles(&self.translation_poles, &self.attitude_poles)
                            .map_err(at("translation_poles"))?,
                    ))
                };
                (law, self.cascade_poles())
            }
            ControllerKind::Euler => (
                Law::Euler(EulerCascade::new(
                    model,
                    EulerGains::from_poles(&self.translation_poles, &self.attitude_poles)
                        .map_err(at("translation_poles"))?,
                )),
                self.cascade_poles(),
            ),
            ControllerKind::Mellinger => (
                Law::Mellinger(MellingerController::new(
                    model,
                    MellingerGains::from_poles(&self.translation_poles, &self.attitude_poles)
                        .map_err(at("translation_poles"))?,
                )),
                self.cascade_poles(),
            ),
            ControllerKind::Brescianini => (
                Law::Brescianini(BrescianiniController::new(
                    model,
                    BrescianiniGains::from_poles(&self.translation_poles, &self.attitude_poles)
                        .map_err(at("translation_poles"))?,
                )),
                self.cascade_poles(),
            ),
        };
        Ok(BuiltLaw { law, poles })
    }

    /// Rejects an integral pole count or an estimator for a law that does not have them,
    /// without designing any gains: whether this configuration's options fit `kind` at all
    /// (`aerobat compare` flies, by default, the kinds whose options fit).
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{ControllerConfig, ControllerKind, Pole};
    /// let mut config = ControllerConfig::default();
    /// assert!(config.check_options(ControllerKind::Euler).is_ok());
    /// config.translation_poles = vec![Pole::Real(-1.5); 3]; // Lee's integral term
    /// assert!(config.check_options(ControllerKind::Lee).is_ok());
    /// let err = config.check_options(ControllerKind::Euler).unwrap_err();
    /// assert_eq!(err.key, "translation_poles");
    /// ```
    pub fn check_options(&self, kind: ControllerKind) -> Result<(), ControllerConfigError> {
        let law = kind.name();
        let unavailable = |key: &'static str, what: &'static str| ControllerConfigError {
            key,
            source: ControlDesignError::NotAvailable { what, law },
        };
        let count = |poles: &[Pole]| poles.iter().map(Pole::order).sum::<usize>();
        let integral = "the integral of the error (one pole more than the plain order)";
        let plain_lists: &[(&'static str, &[Pole], usize)] = match kind {
            ControllerKind::Dynamic | ControllerKind::QuasiStatic => &[],
            ControllerKind::Inertial => &[
                ("along_poles", &self.along_poles, 2),
                ("lateral_poles", &self.lateral_poles, 4),
                ("delta_poles", &self.delta_poles, 2),
            ],
            ControllerKind::Lee => &[],
            ControllerKind::Euler | ControllerKind::Mellinger | ControllerKind::Brescianini => {
                &[("translation_poles", &self.translation_poles, 2)]
            }
        };
        for &(key, poles, plain) in plain_lists {
            if count(poles) != plain {
                return Err(unavailable(key, integral));
            }
        }
        if self.estimator.is_some()
            && !matches!(kind, ControllerKind::Dynamic | ControllerKind::QuasiStatic)
        {
            return Err(unavailable(
                "estimator",
                "the estimator (only the dynamic and quasi-static laws have it)",
            ));
        }
        Ok(())
    }

    fn quasi_static_gains(&self) -> Result<QuasiStaticGains, ControllerConfigError> {
        QuasiStaticGains::from_poles(&self.along_poles, &self.lateral_poles, &self.delta_poles)
            .map_err(|source| ControllerConfigError {
                key: "along_poles",
                source,
            })
    }

    fn quasi_static_poles(&self) -> Vec<(&'static str, Vec<Pole>)> {
        vec![
            ("along", self.along_poles.clone()),
            ("lateral", self.lateral_poles.clone()),
            ("delta", self.delta_poles.clone()),
        ]
    }

    /// The pole lists of the cascade baselines (translation and attitude loops).
    fn cascade_poles(&self) -> Vec<(&'static str, Vec<Pole>)> {
        vec![
            ("translation", self.translation_poles.clone()),
            ("attitude", self.attitude_poles.clone()),
        ]
    }
}

/// The gains of one pole list that may carry the integral, its error naming the list.
fn design_integral<const N: usize, const M: usize>(
    key: &'static str,
    poles: &[Pole],
) -> Result<IntegralGains<N, M>, ControllerConfigError> {
    IntegralGains::design(key, poles).map_err(|source| ControllerConfigError { key, source })
}

/// The gains of one pole list, its error naming the list.
fn design<const N: usize>(
    key: &'static str,
    poles: &[Pole],
) -> Result<ScalarGains<N>, ControllerConfigError> {
    ScalarGains::design(key, poles).map_err(|source| ControllerConfigError { key, source })
}

#[cfg(feature = "serde")]
mod serde_impls {
    //! The file forms: a kind by its name, a pole as a number (real) or `{ re, im }` (a pair).

    use serde::de::{self, Deserializer, MapAccess, Visitor};
    use serde::ser::{SerializeStruct, Serializer};

    use super::{ControllerKind, EstimatorKind, Pole};

    impl<'de> serde::Deserialize<'de> for EstimatorKind {
        fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
            let name = String::deserialize(deserializer)?;
            match name.as_str() {
                "thrust-scale" => Ok(EstimatorKind::ThrustScale),
                "disturbance" => Ok(EstimatorKind::Disturbance),
                "both" => Ok(EstimatorKind::Both),
                other => Err(de::Error::custom(format!(
                    "unknown estimator kind `{other}`; allowed: thrust-scale, disturbance, both"
                ))),
            }
        }
    }

    impl<'de> serde::Deserialize<'de> for ControllerKind {
        fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
            let name = String::deserialize(deserializer)?;
            name.parse().map_err(de::Error::custom)
        }
    }

    impl serde::Serialize for ControllerKind {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            s.serialize_str(self.name())
        }
    }

    impl serde::Serialize for Pole {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            match *self {
                Pole::Real(p) => s.serialize_f64(p),
                Pole::ConjugatePair { re, im } => {
                    let mut st = s.serialize_struct("Pole", 2)?;
                    st.serialize_field("re", &re)?;
                    st.serialize_field("im", &im)?;
                    st.end()
                }
            }
        }
    }

    impl<'de> serde::Deserialize<'de> for Pole {
        fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
            struct PoleVisitor;
            impl<'de> Visitor<'de> for PoleVisitor {
                type Value = Pole;
                fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                    f.write_str("a number (a real pole) or { re = .., im = .. } (a conjugate pair)")
                }
                fn visit_f64<E: de::Error>(self, v: f64) -> Result<Pole, E> {
                    Ok(Pole::Real(v))
                }
                fn visit_i64<E: de::Error>(self, v: i64) -> Result<Pole, E> {
                    Ok(Pole::Real(v as f64))
                }
                fn visit_u64<E: de::Error>(self, v: u64) -> Result<Pole, E> {
                    Ok(Pole::Real(v as f64))
                }
                fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Pole, A::Error> {
                    let (mut re, mut im) = (None, None);
                    while let Some(key) = map.next_key::<String>()? {
                        match key.as_str() {
                            "re" => re = Some(map.next_value::<f64>()?),
                            "im" => im = Some(map.next_value::<f64>()?),
                            other => return Err(de::Error::unknown_field(other, &["re", "im"])),
                        }
                    }
                    match (re, im) {
                        (Some(re), Some(im)) => Ok(Pole::ConjugatePair { re, im }),
                        (None, _) => Err(de::Error::missing_field("re")),
                        (_, None) => Err(de::Error::missing_field("im")),
                    }
                }
            }
            deserializer.deserialize_any(PoleVisitor)
        }
    }
}
