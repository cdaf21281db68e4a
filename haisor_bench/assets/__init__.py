"""PartNet-Mobility furniture: loading, the asset library, retrieval, and the builder of
the bundled library."""

from haisor_bench.assets.builder import build_library
from haisor_bench.assets.library import AssetLibrary, ModelInfo, partnet_category, read_model_info
from haisor_bench.assets.partnet import AssetModel, load_partnet_model
from haisor_bench.assets.retrieval import Retriever

__all__ = [
    "AssetLibrary", "AssetModel", "ModelInfo", "Retriever", "build_library", "load_partnet_model",
    "partnet_category", "read_model_info",
]
