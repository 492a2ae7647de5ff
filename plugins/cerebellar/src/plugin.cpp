// The plugin module's entry points.
#include "purkinje/cerebellar/cerebellar_controller.hpp"

PURKINJE_CONTROLLER_PLUGIN(purkinje::cerebellar::CerebellarController, "cerebellar")
