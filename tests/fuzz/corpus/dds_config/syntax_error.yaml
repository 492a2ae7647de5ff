domain_id: [0
state_topic: {
