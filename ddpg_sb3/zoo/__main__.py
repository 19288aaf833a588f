"""``python -m ddpg_sb3.zoo train|optimize|enjoy|record-video|check|generate-configs|main-job``."""

from ddpg_sb3.zoo.cli import main

if __name__ == "__main__":
    main()
