from medialedit.cli import main

raise SystemExit(main())
