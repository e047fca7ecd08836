/// @file wham_channels.h
/// The LCM channels of a wham run (a fixed contract: logs and tools rely on them).
#ifndef WHAM_CHANNELS_H
#define WHAM_CHANNELS_H

/// wham.scene_t: the scene of the run, as its YAML text.
#define WHAM_CHANNEL_SCENE "WHAM_SCENE"
/// wham.plan_t: the subgoal network and path of Phase 1.
#define WHAM_CHANNEL_PLAN "WHAM_PLAN"
/// wham.trajectory_t: the trajectory of Phase 2.
#define WHAM_CHANNEL_TRAJECTORY "WHAM_TRAJECTORY"
/// wham.command_t: one control tick, controller to plant.
#define WHAM_CHANNEL_COMMAND "WHAM_COMMAND"
/// wham.state_t: the plant's state after a tick.
#define WHAM_CHANNEL_STATE "WHAM_STATE"
/// wham.status_t: heartbeats and the end of the run.
#define WHAM_CHANNEL_STATUS "WHAM_STATUS"
/// Regular expression (for lcm_subscribe(), which anchors it at both ends) matching every channel above.
#define WHAM_CHANNELS_ALL "WHAM_.*"

#endif
