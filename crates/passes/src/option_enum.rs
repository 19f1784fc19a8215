//! [`option_enum!`](crate::option_enum): one definition of an option's values and their names,
//! for the library, the `ashlight` command (`clap::ValueEnum`, with the crate's `clap`
//! feature) and the render-test manifests (`serde::Deserialize`).

/// Gives an option enum its names: `ALL`, `name()`, `FromStr` (an error lists the names),
/// `serde::Deserialize` from the name and, when the calling crate's `clap` feature is on,
/// `clap::ValueEnum` (plain possible values: the enum's doc comments stay the library's).
///
/// ```
/// #[derive(Clone, Copy, Debug, PartialEq)]
/// pub enum Fruit {
///     Apple,
///     BloodOrange,
/// }
/// ashlight_passes::option_enum!(Fruit { Apple => "apple", BloodOrange => "blood-orange" });
///
/// assert_eq!("blood-orange".parse::<Fruit>(), Ok(Fruit::BloodOrange));
/// assert_eq!(Fruit::ALL, [Fruit::Apple, Fruit::BloodOrange]);
/// assert!("pear".parse::<Fruit>().unwrap_err().contains("apple, blood-orange"));
/// ```
#[macro_export]
macro_rules! option_enum {
    ($ty:ident { $($variant:ident => $name:literal),+ $(,)? }) => {
        impl $ty {
            /// Every value, in the order the names are listed.
            pub const ALL: &'static [$ty] = &[$($ty::$variant),+];

            /// The value's name on the command line and in manifests.
            pub fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name),+
                }
            }
        }

        impl ::std::str::FromStr for $ty {
            type Err = ::std::string::String;

            fn from_str(s: &str) -> ::std::result::Result<Self, Self::Err> {
                $ty::ALL.iter().copied().find(|v| v.name() == s).ok_or_else(|| {
                    let names: ::std::vec::Vec<&str> =
                        $ty::ALL.iter().map(|v| v.name()).collect();
                    format!("{s:?} is not one of {}", names.join(", "))
                })
            }
        }

        impl<'de> ::serde::Deserialize<'de> for $ty {
            fn deserialize<D: ::serde::Deserializer<'de>>(
                deserializer: D,
            ) -> ::std::result::Result<Self, D::Error> {
                let name = <::std::string::String as ::serde::Deserialize>::deserialize(
                    deserializer,
                )?;
                name.parse().map_err(<D::Error as ::serde::de::Error>::custom)
            }
        }

        #[cfg(feature = "clap")]
        impl ::clap::ValueEnum for $ty {
            fn value_variants<'a>() -> &'a [Self] {
                $ty::ALL
            }

            fn to_possible_value(&self) -> ::std::option::Option<::clap::builder::PossibleValue> {
                ::std::option::Option::Some(::clap::builder::PossibleValue::new(self.name()))
            }
        }
    };
}
