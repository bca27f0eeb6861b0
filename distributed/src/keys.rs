//! The names of the data model: the unit roles and the Zenoh key
//! expressions of one session (docs/distributed.md, "Data model").
//!
//! Every key of a session starts with `mii/<session>/`. The data-model
//! version is deliberately **not** in the keys: a unit of another version
//! must still be seen, so that it is refused with a message naming both
//! versions instead of silently never meeting the others. It travels in the
//! unit's description ([`crate::wire::UnitInfo`]) and in the header of every
//! binary message ([`crate::wire`]).

use std::fmt;

/// The version of the data model (keys, payload layouts, units, frames)
/// spoken by this build. Bumped on any change of a payload layout.
pub const DATA_MODEL_VERSION: u16 = 1;

/// What a unit does in a distributed run. The name is the unit's identity in
/// the session: there is at most one unit of each role, and units find each
/// other by role name, never by connection order.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Role {
    /// The ship-motion provider: the motion of G at the grid times.
    Motion,
    /// The person model (Graham block or pendulum) at its deck station.
    Person,
    /// The load model (slung load or cart).
    Load,
    /// The link between the person's hands and the load.
    Link,
}

impl Role {
    /// Every role, in the order the coordinator lists them.
    pub const ALL: [Role; 4] = [Role::Motion, Role::Person, Role::Load, Role::Link];

    /// The role's name in keys and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Role::Motion => "motion",
            Role::Person => "person",
            Role::Load => "load",
            Role::Link => "link",
        }
    }

    /// The role of a name (as written on the command line or in a key).
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.name() == s)
    }
}

impl fmt::Display for Role {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Checks a session name: 1 to 64 characters of `[A-Za-z0-9_-]` (it becomes
/// one chunk of every key).
pub fn check_session(name: &str) -> Result<(), String> {
    let ok = !name.is_empty()
        && name.len() <= 64
        && name
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-');
    if ok {
        Ok(())
    } else {
        Err(format!(
            "session name {name:?}: expected 1 to 64 letters, digits, '_' or '-'"
        ))
    }
}

/// The key expressions of one session.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Keys {
    session: String,
}

impl Keys {
    /// The keys of session `session` (checked by [`check_session`]).
    pub fn new(session: &str) -> Result<Self, String> {
        check_session(session)?;
        Ok(Self {
            session: session.to_string(),
        })
    }

    /// The session name.
    pub fn session(&self) -> &str {
        &self.session
    }

    fn key(&self, rest: &str) -> String {
        format!("mii/{}/{rest}", self.session)
    }

    /// Everything of the session (the viewer's and a recorder's subscription).
    pub fn all(&self) -> String {
        self.key("**")
    }

    /// The liveliness token of a unit: `mii/<s>/alive/<role>/<zid>`; the
    /// Zenoh id makes two units claiming one role visible as two tokens.
    pub fn alive(&self, role: Role, zid: &str) -> String {
        self.key(&format!("alive/{role}/{zid}"))
    }

    /// The liveliness tokens of one role.
    pub fn alive_role(&self, role: Role) -> String {
        self.key(&format!("alive/{role}/*"))
    }

    /// Every unit's liveliness token.
    pub fn alive_all(&self) -> String {
        self.key("alive/*/*")
    }

    /// The coordinator's liveliness token.
    pub fn coordinator_alive(&self) -> String {
        self.key("coordinator/alive")
    }

    /// A unit's description, answered by a queryable: `mii/<s>/info/<role>`.
    pub fn info(&self, role: Role) -> String {
        self.key(&format!("info/{role}"))
    }

    /// Every unit's description.
    pub fn info_all(&self) -> String {
        self.key("info/*")
    }

    /// The coordinator's run announcement and commands (JSON).
    pub fn control(&self) -> String {
        self.key("control")
    }

    /// Requests to the coordinator from `mii dist ctl` and the viewer (JSON).
    pub fn command(&self) -> String {
        self.key("command")
    }

    /// The step clock (binary): the coordinator releases step `k`.
    pub fn tick(&self) -> String {
        self.key("tick")
    }

    /// The motion of G (binary), from the motion provider.
    pub fn ship(&self) -> String {
        self.key("data/ship")
    }

    /// A model's link attachment point (binary).
    pub fn attach(&self, role: Role) -> String {
        self.key(&format!("data/attach/{role}"))
    }

    /// The link force (binary).
    pub fn link(&self) -> String {
        self.key("data/link")
    }

    /// A model's outputs at a grid time (binary).
    pub fn output(&self, role: Role) -> String {
        self.key(&format!("data/output/{role}"))
    }

    /// A unit's state changes and errors (JSON).
    pub fn status(&self, role: Role) -> String {
        self.key(&format!("status/{role}"))
    }

    /// Every unit's status.
    pub fn status_all(&self) -> String {
        self.key("status/*")
    }

    /// What the coordinator publishes for viewers (JSON): `view/info`,
    /// `view/frame`, `view/event`, `view/state`.
    pub fn view(&self, what: &str) -> String {
        self.key(&format!("view/{what}"))
    }

    /// Every viewer topic.
    pub fn view_all(&self) -> String {
        self.key("view/*")
    }

    /// The role and Zenoh id of a liveliness key of this session, if it is one.
    pub fn parse_alive(&self, key: &str) -> Option<(Role, String)> {
        let rest = key.strip_prefix(&format!("mii/{}/alive/", self.session))?;
        let (role, zid) = rest.split_once('/')?;
        Some((Role::from_name(role)?, zid.to_string()))
    }

    /// The role of a per-role key `mii/<s>/<prefix>/<role>`.
    pub fn parse_role(&self, prefix: &str, key: &str) -> Option<Role> {
        let rest = key.strip_prefix(&format!("mii/{}/{prefix}/", self.session))?;
        Role::from_name(rest)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roles_round_trip_through_their_names() {
        for r in Role::ALL {
            assert_eq!(Role::from_name(r.name()), Some(r));
        }
        assert_eq!(Role::from_name("hub"), None);
    }

    #[test]
    fn session_names_are_one_key_chunk() {
        assert!(check_session("deck-1_a").is_ok());
        for bad in ["", "a/b", "a*", "a b", "$x", &"x".repeat(65)] {
            assert!(check_session(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn liveliness_keys_parse_back_to_role_and_id() {
        let k = Keys::new("s1").unwrap();
        let key = k.alive(Role::Load, "a1b2");
        assert_eq!(key, "mii/s1/alive/load/a1b2");
        assert_eq!(k.parse_alive(&key), Some((Role::Load, "a1b2".into())));
        assert_eq!(k.parse_alive("mii/s2/alive/load/a1b2"), None);
        assert_eq!(k.parse_alive("mii/s1/alive/hub/a1b2"), None);
        assert_eq!(
            k.parse_role("data/output", &k.output(Role::Person)),
            Some(Role::Person)
        );
    }
}
