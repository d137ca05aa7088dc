// pdsim's transport layer in one include: participant, typed writers/readers, QoS, topics.
#pragma once

#include "transport/channel.h"
#include "transport/dds_config.h"
#include "transport/errors.h"
#include "transport/participant.h"
#include "transport/peer_check.h"
#include "transport/qos_table.h"
#include "transport/topics.h"
