# Filled by the app work.
