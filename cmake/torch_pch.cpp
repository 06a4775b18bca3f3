// The unit that ffr_torch_pch compiles to build the precompiled torch/torch.h (cmake/TorchPch.cmake).
