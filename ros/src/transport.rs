//! [`Transport`]: one ROS 2 node on DDS/RTPS (ros2-client over RustDDS): its domain, its
//! namespace, the loopback-only restriction, and typed publishers and subscriptions made
//! from the deployment's topic names and QoS.
//!
//! Loopback only: the participant's multicast, unicast locators and discovery
//! announcements use 127.0.0.1 only (RustDDS's network filter); the sockets still bind to
//! the wildcard address. Topic names are ROS 2 names (mapped to DDS `rt/…` by ros2-client);
//! type names are the ROS 2 ones (`sensor_msgs::msg::dds_::JointState_` on the wire).

use std::net::{IpAddr, Ipv4Addr};

use ros2_client::action::ActionServerQosPolicies;
use ros2_client::dds::rustdds::DomainParticipantBuilder;
use ros2_client::qos::{Durability, History, QosProfile, Reliability as RosReliability, WhenFull};
use ros2_client::{
    Context, Message, MessageTypeName, Name, Node, NodeName, NodeOptions, Publisher,
    ServiceMapping, Subscription,
};

use crate::deployment::{QosSpec, Reliability, RmwImplementation, Wiring};
use crate::execute_task::action_type;
use crate::goal_server::ExecuteTaskServer;
use crate::RosError;

/// A node of the deployment's domain and namespace.
pub struct Transport {
    node: Node,
    /// `""` for the root namespace, else `/a/b`: relative topic names go under it.
    namespace: String,
    // Dropped after the node (field order): the participant announces the node's exit.
    _context: Context,
}

impl Transport {
    /// Opens node `name` on the wiring's domain and namespace.
    pub fn open(name: &str, wiring: &Wiring) -> Result<Transport, RosError> {
        let d = &wiring.deployment;
        let mut builder = DomainParticipantBuilder::new(wiring.domain_id);
        if d.loopback_only {
            builder = builder.with_only_networks([IpAddr::V4(Ipv4Addr::LOCALHOST)]);
        }
        let participant = builder.build().map_err(|e| RosError::Middleware {
            what: format!("cannot join DDS domain {}", wiring.domain_id),
            detail: format!("{e:?}"),
        })?;
        let context =
            Context::from_domain_participant(participant).map_err(|e| RosError::Middleware {
                what: "cannot create the ROS 2 context".into(),
                detail: format!("{e:?}"),
            })?;
        let namespace = if d.namespace.is_empty() {
            "/".to_string()
        } else if d.namespace.starts_with('/') {
            d.namespace.clone()
        } else {
            format!("/{}", d.namespace)
        };
        let node_name = NodeName::new(&namespace, name).map_err(|e| RosError::Name {
            name: format!("{namespace}/{name}"),
            detail: format!("{e:?}"),
        })?;
        let node = context
            .new_node(node_name, NodeOptions::new())
            .map_err(|e| RosError::Middleware {
                what: format!("cannot create node `{name}`"),
                detail: format!("{e:?}"),
            })?;
        Ok(Transport {
            node,
            namespace: namespace.trim_end_matches('/').to_string(),
            _context: context,
        })
    }

    /// A publisher of `M` on `topic`.
    pub fn publisher<M: Message>(
        &mut self,
        topic: &str,
        type_name: MessageTypeName,
        qos: &QosSpec,
    ) -> Result<Publisher<M>, RosError> {
        let qos = profile(qos);
        let t = self.topic(topic, type_name, &qos)?;
        self.node
            .create_publisher(&t, Some(qos))
            .map_err(|e| RosError::Middleware {
                what: format!("cannot publish on `{topic}`"),
                detail: format!("{e:?}"),
            })
    }

    /// A subscription to `M` on `topic`.
    pub fn subscription<M: Message + 'static>(
        &mut self,
        topic: &str,
        type_name: MessageTypeName,
        qos: &QosSpec,
    ) -> Result<Subscription<M>, RosError> {
        let qos = profile(qos);
        let t = self.topic(topic, type_name, &qos)?;
        self.node
            .create_subscription(&t, Some(qos))
            .map_err(|e| RosError::Middleware {
                what: format!("cannot subscribe to `{topic}`"),
                detail: format!("{e:?}"),
            })
    }

    /// The `ExecuteTask` action server named `action` (a ROS 2 name, relative ones under
    /// the namespace), framed for the peers' middleware (`rmw_implementation`, else
    /// `RMW_IMPLEMENTATION`, else Fast DDS's framing).
    pub fn execute_task_server(
        &mut self,
        action: &str,
        rmw: Option<RmwImplementation>,
    ) -> Result<ExecuteTaskServer, RosError> {
        let rmw = match rmw {
            Some(r) => r,
            None => match std::env::var("RMW_IMPLEMENTATION") {
                Ok(name) if !name.trim().is_empty() => RmwImplementation::from_name(&name)
                    .ok_or_else(|| RosError::Middleware {
                        what: format!("RMW_IMPLEMENTATION={name}"),
                        detail: "services and actions are framed for rmw_fastrtps_cpp or rmw_cyclonedds_cpp only".into(),
                    })?,
                _ => RmwImplementation::FastRtps,
            },
        };
        let mapping = match rmw {
            RmwImplementation::FastRtps => ServiceMapping::Enhanced,
            RmwImplementation::CycloneDds => ServiceMapping::Cyclone,
        };
        let full = self.full_name(action);
        let name = topic_name(&full)?;
        // ROS 2's action QoS: reliable volatile services and feedback, a transient-local
        // status topic (a late client sees the goals' states).
        let service = QosProfile::subscription_default()
            .reliability(RosReliability::Reliable {
                when_full: WhenFull::DEFAULT,
            })
            .durability(Durability::Volatile)
            .history(History::KeepLast { depth: 10 });
        let status = service.clone().durability(Durability::TransientLocal);
        let qos = ActionServerQosPolicies {
            goal_service: service.clone(),
            result_service: service.clone(),
            cancel_service: service.clone(),
            feedback_publisher: service,
            status_publisher: status,
        };
        self.node
            .create_action_server(mapping, &name, &action_type(), qos)
            .map_err(|e| RosError::Middleware {
                what: format!("cannot serve the action `{action}`"),
                detail: format!("{e:?}"),
            })
    }

    fn full_name(&self, topic: &str) -> String {
        // Relative names are resolved here, against the namespace (ros2-client's own
        // resolution doubles the slash of the root namespace).
        if topic.starts_with('/') {
            topic.to_string()
        } else {
            format!("{}/{topic}", self.namespace)
        }
    }

    fn topic(
        &self,
        topic: &str,
        type_name: MessageTypeName,
        qos: &QosProfile,
    ) -> Result<ros2_client::dds::rustdds::Topic, RosError> {
        let name = topic_name(&self.full_name(topic))?;
        self.node
            .create_topic(&name, type_name, qos)
            .map_err(|e| RosError::Middleware {
                what: format!("cannot create topic `{topic}`"),
                detail: format!("{e:?}"),
            })
    }
}

/// The ROS 2 name of a topic written in a deployment file.
pub fn topic_name(topic: &str) -> Result<Name, RosError> {
    Name::parse(topic).map_err(|e| RosError::Name {
        name: topic.to_string(),
        detail: format!("{e:?}"),
    })
}

fn profile(q: &QosSpec) -> QosProfile {
    let reliability = match q.reliability {
        Reliability::BestEffort => RosReliability::BestEffort,
        // A control loop never waits for send-buffer space: a full window fails the write
        // (ignored: the next period sends a newer command).
        Reliability::Reliable => RosReliability::Reliable {
            when_full: WhenFull::Fail,
        },
    };
    QosProfile::subscription_default()
        .reliability(reliability)
        .history(History::KeepLast {
            depth: q.depth.max(1),
        })
}
