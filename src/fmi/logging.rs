//! Log categories and the sink that carries messages to the environment.

/// The log categories the unit declares: (name, description).
pub const CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Calls of the FMI functions and what they did"),
    (
        "logSolver",
        "Progress of the solver: steps, time steps, pressure-solve iterations",
    ),
    ("logStatusWarning", "Warnings"),
    ("logStatusDiscard", "Steps that could not be completed"),
    (
        "logStatusError",
        "Errors: refused values, illegal call sequences, failures",
    ),
    ("logStatusFatal", "Fatal errors"),
    ("logAll", "Every message"),
];

/// One of [`CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// FMI calls.
    Events = 0,
    /// Solver progress.
    Solver = 1,
    /// Warnings.
    Warning = 2,
    /// Discarded steps.
    Discard = 3,
    /// Errors.
    Error = 4,
    /// Fatal errors.
    Fatal = 5,
}

impl Category {
    /// The declared name.
    pub fn name(self) -> &'static str {
        CATEGORIES[self as usize].0
    }
}

/// Where an instance's messages go: (status, category name, message).
pub type LogSink = Box<dyn Fn(super::Status, &str, &str) + Send>;

/// Which categories are on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogFilter {
    /// Per category (indices of [`CATEGORIES`] without logAll).
    pub enabled: [bool; 6],
}

impl LogFilter {
    /// As fmi2Instantiate leaves it: status categories on, the debug ones as `debug`.
    pub fn new(debug: bool) -> LogFilter {
        let mut filter = LogFilter { enabled: [true; 6] };
        filter.set(debug, &[]).expect("no names to check");
        filter
    }

    /// Whether a message of `category` goes out.
    pub fn passes(&self, category: Category) -> bool {
        self.enabled[category as usize]
    }

    /// fmi2SetDebugLogging. With no categories, the debug categories follow
    /// `on` and the status categories are on; otherwise each named category
    /// (or every one, for logAll) follows `on`. An unknown name is an error
    /// and changes nothing.
    pub fn set(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        if categories.is_empty() {
            for (k, enabled) in self.enabled.iter_mut().enumerate() {
                *enabled = on || k >= Category::Warning as usize;
            }
            return Ok(());
        }
        let mut enabled = self.enabled;
        for name in categories {
            match CATEGORIES.iter().position(|(n, _)| n == name) {
                Some(6) => enabled = [on; 6],
                Some(k) => enabled[k] = on,
                None => {
                    return Err(format!(
                        "unknown log category '{name}'; declared: {}",
                        CATEGORIES
                            .iter()
                            .map(|c| c.0)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ))
                }
            }
        }
        self.enabled = enabled;
        Ok(())
    }
}
