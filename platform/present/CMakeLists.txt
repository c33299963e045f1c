# Placeholder: urushi::platform (the headless presenter, and the GLFW window where GLFW is found) arrives here.
