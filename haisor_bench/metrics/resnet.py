"""ResNet-18 (He et al. 2016: BasicBlock, [2, 2, 2, 2]) in plain torch, with a stem for
any number of input channels and a configurable base width; one sigmoid-ready logit out,
or a feature vector (a generator's floor encoder)."""

from __future__ import annotations

import torch
from torch import nn
from torch.nn import functional as F

BLOCKS = (2, 2, 2, 2)


class BasicBlock(nn.Module):
    def __init__(self, c_in: int, c_out: int, stride: int):
        super().__init__()
        self.conv1 = nn.Conv2d(c_in, c_out, 3, stride, 1, bias=False)
        self.bn1 = nn.BatchNorm2d(c_out)
        self.conv2 = nn.Conv2d(c_out, c_out, 3, 1, 1, bias=False)
        self.bn2 = nn.BatchNorm2d(c_out)
        self.shortcut = nn.Identity()
        if stride != 1 or c_in != c_out:
            self.shortcut = nn.Sequential(nn.Conv2d(c_in, c_out, 1, stride, bias=False), nn.BatchNorm2d(c_out))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        y = F.relu(self.bn1(self.conv1(x)))
        return F.relu(self.bn2(self.conv2(y)) + self.shortcut(x))


class ResNet18(nn.Module):
    """7×7/2 convolution and 3×3/2 max-pool stem, four stages of two basic blocks
    (width, 2·width, 4·width, 8·width), global average pooling, a linear layer to one logit
    (``outputs=1``) or to ``outputs`` features."""

    def __init__(self, in_channels: int, width: int = 64, outputs: int = 1):
        super().__init__()
        self.stem = nn.Sequential(nn.Conv2d(in_channels, width, 7, 2, 3, bias=False), nn.BatchNorm2d(width),
                                  nn.ReLU(inplace=True), nn.MaxPool2d(3, 2, 1))
        blocks, c_in = [], width
        for stage, n in enumerate(BLOCKS):
            c_out = width * 2 ** stage
            for k in range(n):
                blocks.append(BasicBlock(c_in, c_out, 2 if stage > 0 and k == 0 else 1))
                c_in = c_out
        self.blocks = nn.Sequential(*blocks)
        self.head = nn.Linear(c_in, outputs)
        for m in self.modules():
            if isinstance(m, nn.Conv2d):
                nn.init.kaiming_normal_(m.weight, mode="fan_out", nonlinearity="relu")
        for block in self.blocks:  # each residual branch starts as the identity
            nn.init.zeros_(block.bn2.weight)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """(B, C, H, W) → (B,) logits, or (B, outputs) features."""
        out = self.head(self.blocks(self.stem(x)).mean(dim=(2, 3)))
        return out.squeeze(1) if out.shape[1] == 1 else out


def fold_batchnorm(model: nn.Module) -> nn.Module:
    """The model for inference with every BatchNorm folded into the convolution registered
    just before it, which here is the one it normalises (the same outputs, fewer passes
    over memory). Works in place; eval mode."""
    model.eval()
    for module in model.modules():
        names = list(module._modules)
        for a, b in zip(names, names[1:]):
            conv, bn = module._modules[a], module._modules[b]
            if isinstance(conv, nn.Conv2d) and isinstance(bn, nn.BatchNorm2d):
                module._modules[a] = _folded(conv, bn)
                module._modules[b] = nn.Identity()
    return model


@torch.no_grad()
def _folded(conv: nn.Conv2d, bn: nn.BatchNorm2d) -> nn.Conv2d:
    scale = bn.weight / torch.sqrt(bn.running_var + bn.eps)
    fused = nn.Conv2d(conv.in_channels, conv.out_channels, conv.kernel_size, conv.stride, conv.padding,
                      bias=True)
    fused.weight.copy_(conv.weight * scale[:, None, None, None])
    bias = conv.bias if conv.bias is not None else torch.zeros_like(bn.running_mean)
    fused.bias.copy_((bias - bn.running_mean) * scale + bn.bias)
    return fused
