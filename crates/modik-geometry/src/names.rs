//! The names users type for a choice (a placement, a tracking mode), and the
//! error for a name that is none of them.

/// A name that is none of a choice's names: what the crate's `FromStr`
/// implementations of user-facing enums return.
///
/// ```
/// use modik_geometry::{UnknownName, parse_name};
///
/// let error = parse_name("colour", "mauve", [("red", 0), ("green", 1), ("blue", 2)])
///     .expect_err("not a colour");
/// assert_eq!(error.to_string(), "unknown colour 'mauve' (expected red, green or blue)");
/// assert_eq!(error.expected, ["red", "green", "blue"]);
/// ```
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} '{name}' (expected {})", list(expected))]
pub struct UnknownName {
    /// What the name was to name: `placement`, `sort key`.
    pub what: &'static str,
    /// The name given.
    pub name: String,
    /// Every valid name, in the order the choice lists them.
    pub expected: Vec<&'static str>,
}

/// `a`, `a or b`, `a, b or c`.
fn list(names: &[&str]) -> String {
    match names {
        [] => String::new(),
        [only] => (*only).to_owned(),
        [rest @ .., last] => format!("{} or {last}", rest.join(", ")),
    }
}

/// The value of the choice named `text` among `choices` (name, value), or
/// an [`UnknownName`] of `what` listing every name.
///
/// # Errors
/// [`UnknownName`] when no choice is named `text`.
pub fn parse_name<T>(
    what: &'static str,
    text: &str,
    choices: impl IntoIterator<Item = (&'static str, T)>,
) -> Result<T, UnknownName> {
    let mut expected = Vec::new();
    for (name, value) in choices {
        if name == text {
            return Ok(value);
        }
        expected.push(name);
    }
    Err(UnknownName {
        what,
        name: text.to_owned(),
        expected,
    })
}

/// Implements `Display` (the name) and `FromStr` (any of the names, else
/// [`UnknownName`] of `what`) for a user-facing enum from its `ALL` (every
/// choice, `Copy` values) and `name()`:
///
/// ```
/// #[derive(Debug, Clone, Copy, PartialEq)]
/// enum Colour {
///     Red,
///     Blue,
/// }
///
/// impl Colour {
///     const ALL: [Colour; 2] = [Colour::Red, Colour::Blue];
///
///     fn name(self) -> &'static str {
///         match self {
///             Colour::Red => "red",
///             Colour::Blue => "blue",
///         }
///     }
/// }
///
/// modik_geometry::impl_names!(Colour, "colour");
///
/// assert_eq!("blue".parse::<Colour>(), Ok(Colour::Blue));
/// assert_eq!(Colour::Red.to_string(), "red");
/// let error = "green".parse::<Colour>().expect_err("not a colour");
/// assert_eq!(error.to_string(), "unknown colour 'green' (expected red or blue)");
/// ```
#[macro_export]
macro_rules! impl_names {
    ($choice:ty, $what:literal) => {
        impl ::std::fmt::Display for $choice {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl ::std::str::FromStr for $choice {
            type Err = $crate::UnknownName;

            fn from_str(text: &str) -> ::std::result::Result<Self, Self::Err> {
                $crate::parse_name(
                    $what,
                    text,
                    Self::ALL.into_iter().map(|choice| (choice.name(), choice)),
                )
            }
        }
    };
}
