urushi_module(interaction
  SOURCES gestures.cpp interaction.cpp recording.cpp settings.cpp
  DEPENDS urushi::base glm::glm)
