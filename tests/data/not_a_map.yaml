rooms:
  - kitchen
