//! The settings a user chooses by name: the engine, the RMS method, the steady-state mode and
//! the contact-ratio mode. Kept below every other module so that an [`Error`](crate::Error)'s
//! [`Hint`](crate::error::Hint) can name them; `solve` and `params` re-export them where they
//! are used.

crate::spelling::spelled! {
    /// Which engine integrates the equations of motion.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    #[strum(serialize_all = "lowercase")]
    pub enum Engine for "engine" {
        /// Exact piecewise-linear propagation (matrix exponentials), the fast default.
        #[default]
        Exact,
        /// Classical Runge-Kutta, the reference.
        Rk,
    }
}

crate::spelling::spelled! {
    /// How the RMS over the record is measured (docs/model.md section 6.1).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    #[strum(serialize_all = "lowercase")]
    pub enum RmsMethod for "RMS method" {
        /// Uniform samples (`samples_per_cycle` per stage-I cycle from the window start).
        #[default]
        Sampled,
        /// Integrated exactly per segment (exact engine only; the RK engine samples).
        Exact,
    }
}

crate::spelling::spelled! {
    /// How a steady state is found (docs/orbits.md, "Steady states by shooting").
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    #[strum(serialize_all = "lowercase")]
    pub enum Steady for "steady-state mode" {
        /// March through the whole transient and record.
        March,
        /// March a short transient, then shoot the periodic orbit; fail if shooting fails.
        Shoot,
        /// March, shooting once the marched states repeat; keep the orbit only when it is stable
        /// and marching reaches it, otherwise march on, the transient lengthened while the
        /// record has not settled (the default: the settled answer).
        #[default]
        Auto,
    }
}

impl Steady {
    pub fn is_march(&self) -> bool {
        *self == Steady::March
    }

    /// The mode of a settings file that names none: marching, the mode such files were
    /// written with before `auto` became the default (and the one left out of the JSON form).
    pub fn absent() -> Steady {
        Steady::March
    }
}

crate::spelling::spelled! {
    /// Which contact ratio drives the stiffness wave.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    #[strum(serialize_all = "lowercase")]
    pub enum ContactRatioMode for "contact-ratio mode" {
        /// The paper's formula (reproduces its Tables 2-3).
        #[default]
        Paper,
        /// Contact capped at the interference points.
        Capped,
    }
}

crate::spelling::spelled! {
    /// How the teeth of a mesh touch (docs/model.md section 4).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    #[strum(serialize_all = "lowercase")]
    pub enum ContactLaw for "contact law" {
        /// The backlash function: teeth separate inside the clearance (the paper's model).
        #[default]
        Backlash,
        /// Contact always kept, `f(d) = d - beta` for every `d`: the linear time-varying
        /// model, the baseline that shows what contact loss adds.
        Linear,
    }
}

impl ContactLaw {
    pub fn is_backlash(&self) -> bool {
        *self == ContactLaw::Backlash
    }
}
