"""Where the project's data lives (models/, diagrams/, task_sequences/)."""

from pathlib import Path

PROJECT_ROOT = Path(__file__).resolve().parents[1]
MODELS_DIR = PROJECT_ROOT / "models"
DIAGRAMS_DIR = PROJECT_ROOT / "diagrams"
MODELS_PACKAGE = "drake_director_models"
